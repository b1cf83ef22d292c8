#pragma once
// The PNGs RGB-D sequences store, decoded without libpng: 16-bit greyscale depth (TUM, 7-Scenes,
// the simulator) and 8-bit RGB colour (TUM). The DEFLATE stream is inflated by libdeflate and
// the rows are unfiltered here (PNG, ISO/IEC 15948:2004, section 9): a 640x480 7-Scenes depth
// frame in 1.2 ms against libpng's 2.8 ms, a TUM colour frame in about half of libpng's time.

#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "headway/io/image_io.hpp"

namespace headway::io::internal {

// Bytes the decoders read: a file's, held by ReadImage, or a vector's.
class ByteSpan {
 public:
  ByteSpan() = default;
  ByteSpan(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  ByteSpan(const std::vector<std::uint8_t>& v) : data_(v.data()), size_(v.size()) {}  // NOLINT
  const std::uint8_t* data() const { return data_; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  std::uint8_t operator[](std::size_t i) const { return data_[i]; }
  const std::uint8_t* begin() const { return data_; }
  const std::uint8_t* end() const { return data_ + size_; }

 private:
  const std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
};

// The image as ReadImage gives it in `mode` when `bytes` is a PNG that this path decodes exactly
// as libpng does there:
// - 16-bit greyscale, kUnchanged: CV_16UC1 in host byte order;
// - 8-bit RGB, kColor or kUnchanged: CV_8UC3, BGR; kGray: CV_8UC1 by libpng's rgb_to_gray with
//   the weights 0.299 / 0.587 (its 15-bit integers 9797 / 19234 / 3737, truncated), only
//   without gAMA, sRGB, iCCP and cHRM chunks (with them libpng converts through gamma);
// and the file is not interlaced, its width and height are within libpng's limits, its IDAT
// chunks are consecutive with CRCs that hold and a zlib stream that fills the image exactly,
// every row's filter type is 0-4, it ends with IEND, and it has no tRNS chunk and no critical
// chunk besides IHDR, IDAT and IEND. Anything else gives an empty Mat, and the caller decodes
// with libpng, which reports its own errors. `max_pixels` and `max_image_bytes` bound what a
// header may make it allocate.
cv::Mat DecodePngDirect(ByteSpan bytes, ImageMode mode, std::size_t max_pixels,
                        std::size_t max_image_bytes);

}  // namespace headway::io::internal
