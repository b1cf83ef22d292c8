#pragma once
// 16-bit greyscale PNGs decoded without libpng: the depth images RGB-D sequences store (TUM,
// 7-Scenes, the simulator), two to three tenths of the visual front end's decoding. The
// DEFLATE stream is inflated by libdeflate and the rows are unfiltered here (PNG, ISO/IEC
// 15948:2004, section 9), 1.7 ms a 640x480 7-Scenes frame against libpng's 2.8 ms.

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace headway::io::internal {

// The image (CV_16UC1, host byte order) when `bytes` is a PNG that this path decodes exactly as
// libpng does: 16-bit greyscale, not interlaced, width and height within libpng's limits,
// consecutive IDAT chunks whose CRCs hold and whose zlib stream fills the image exactly, every
// row's filter type 0-4, an IEND chunk, and no critical chunk besides IHDR, IDAT and IEND
// (ancillary chunks are skipped: gAMA and cHRM change nothing libpng returns here). Anything
// else gives an empty Mat, and the caller decodes with libpng, which reports its own errors.
// `max_pixels` and `max_image_bytes` bound what a header may make it allocate.
cv::Mat DecodeGray16Png(const std::vector<std::uint8_t>& bytes, std::size_t max_pixels,
                        std::size_t max_image_bytes);

}  // namespace headway::io::internal
