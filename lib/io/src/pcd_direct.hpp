#pragma once
// The PCD files Headway writes (cloud.pcd: PointXYZRGB, binary compressed), encoded and decoded
// without PCL (its pcl_io pulls in VTK: some 70 libraries and 60 ms to load). The format is
// PCL's "PCD v0.7" (pointclouds.org, "The PCD (Point Cloud Data) file format"): an ASCII header,
// then for DATA binary_compressed the compressed and the uncompressed size (32-bit little-endian)
// and one LZF block (liblzf) holding every point's x, then every y, z and rgb (field by field).

#include <optional>
#include <string>
#include <string_view>

#include "headway/pointcloud/filters.hpp"

namespace headway::io::internal {

// The whole file: header (FIELDS x y z rgb, TYPE F F F U as PCL 1.13 writes a PointXYZRGB cloud,
// VIEWPOINT from the cloud's sensor origin and orientation) and data. A cloud whose width x
// height is not its size is written as one row. Throws std::length_error for a cloud over 2^28
// points (LZF's 32-bit lengths) and std::runtime_error if LZF fails.
std::string EncodePcdBinaryCompressed(const pointcloud::ColorCloud& cloud);

// The cloud when `bytes` is a PCD of exactly that layout (any comments, VERSION 0.7, FIELDS x y z
// rgb, SIZE 4 4 4 4, TYPE F F F U, COUNT 1 1 1 1, POINTS = WIDTH x HEIGHT, DATA binary_compressed,
// an LZF block that fills the points exactly and ends the file), as PCL's reader gives it:
// width, height, sensor origin and orientation from the header, is_dense when every x y z is
// finite. Anything else gives nullopt, and the caller reads the file with PCL.
std::optional<pointcloud::ColorCloud> DecodeOwnPcd(std::string_view bytes);

// Whether `bytes` could be a PCD that PCL's reader can be handed: a header with FIELDS, SIZE,
// TYPE (and COUNT) of one length, sizes 1/2/4/8, types I/U/F, WIDTH x HEIGHT = POINTS and a DATA
// line of ascii, binary (with the points' bytes after it) or binary_compressed (with its two
// sizes). PCL 1.13's reader crashes on some files without them (a file of one word, no DATA).
bool PlausiblePcd(std::string_view bytes);

}  // namespace headway::io::internal
