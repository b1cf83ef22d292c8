#include "png_gray16.hpp"

#include <libdeflate.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>

namespace headway::io::internal {
namespace {

constexpr std::uint8_t kSignature[8] = {137, 80, 78, 71, 13, 10, 26, 10};
constexpr std::uint32_t kMaxChunk = 0x7fffffffu;  // PNG's limit on a chunk's length
constexpr std::uint32_t kMaxSide = 1000000;       // libpng's default user width/height limit

std::uint32_t Be32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}

bool TypeIs(const std::uint8_t* type, const char* name) { return std::memcmp(type, name, 4) == 0; }

// A chunk's CRC covers its type and data.
bool CrcHolds(const std::uint8_t* type, std::uint32_t length) {
  return libdeflate_crc32(0, type, 4 + static_cast<std::size_t>(length)) == Be32(type + 4 + length);
}

struct Decompressor {
  libdeflate_decompressor* d = libdeflate_alloc_decompressor();
  ~Decompressor() {
    if (d != nullptr) libdeflate_free_decompressor(d);
  }
};

// Reverses the row filters in place (2 bytes a pixel): `rows` holds height rows of a filter
// byte then `stride` bytes. False on a filter type beyond 4.
bool Unfilter(std::uint8_t* rows, std::size_t stride, std::size_t height) {
  constexpr std::size_t bpp = 2;
  const std::vector<std::uint8_t> zero(stride, 0);
  const std::uint8_t* prev = zero.data();
  for (std::size_t r = 0; r < height; ++r) {
    std::uint8_t* row = rows + r * (stride + 1);
    const std::uint8_t filter = row[0];
    std::uint8_t* x = row + 1;
    switch (filter) {
      case 0:
        break;
      case 1:  // Sub
        for (std::size_t i = bpp; i < stride; ++i)
          x[i] = static_cast<std::uint8_t>(x[i] + x[i - bpp]);
        break;
      case 2:  // Up
        for (std::size_t i = 0; i < stride; ++i) x[i] = static_cast<std::uint8_t>(x[i] + prev[i]);
        break;
      case 3:  // Average
        for (std::size_t i = 0; i < bpp; ++i)
          x[i] = static_cast<std::uint8_t>(x[i] + (prev[i] >> 1));
        for (std::size_t i = bpp; i < stride; ++i) {
          x[i] = static_cast<std::uint8_t>(x[i] + ((x[i - bpp] + prev[i]) >> 1));
        }
        break;
      case 4:  // Paeth
        for (std::size_t i = 0; i < bpp; ++i) x[i] = static_cast<std::uint8_t>(x[i] + prev[i]);
        for (std::size_t i = bpp; i < stride; ++i) {
          const int a = x[i - bpp], b = prev[i], c = prev[i - bpp];
          const int pa = std::abs(b - c), pb = std::abs(a - c), pc = std::abs(a + b - 2 * c);
          const int predictor = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
          x[i] = static_cast<std::uint8_t>(x[i] + predictor);
        }
        break;
      default:
        return false;
    }
    prev = x;
  }
  return true;
}

}  // namespace

cv::Mat DecodeGray16Png(const std::vector<std::uint8_t>& bytes, std::size_t max_pixels,
                        std::size_t max_image_bytes) {
  const std::uint8_t* p = bytes.data();
  const std::size_t n = bytes.size();
  if (n < 8 + 25 || std::memcmp(p, kSignature, 8) != 0) return {};
  std::size_t pos = 8;
  std::uint32_t width = 0, height = 0;
  // The concatenated IDAT data and the inflated rows, kept per thread: a fresh 600 kB buffer
  // for every frame costs its page faults, a fifth of the decoding.
  thread_local std::vector<std::uint8_t> stream, rows;
  stream.clear();
  bool ihdr = false, iend = false;
  int idat_state = 0;  // 0 none yet, 1 in the IDAT run, 2 after it
  while (pos + 12 <= n && !iend) {
    const std::uint32_t length = Be32(p + pos);
    const std::uint8_t* type = p + pos + 4;
    if (length > kMaxChunk || length > n - pos - 12) return {};
    const std::uint8_t* data = type + 4;
    const bool critical = (type[0] & 0x20) == 0;
    if (!ihdr) {
      // IHDR first: 16-bit greyscale, deflate, adaptive filtering, no interlace.
      if (!TypeIs(type, "IHDR") || length != 13 || !CrcHolds(type, length)) return {};
      width = Be32(data);
      height = Be32(data + 4);
      if (width == 0 || height == 0 || width > kMaxSide || height > kMaxSide) return {};
      if (data[8] != 16 || data[9] != 0 || data[10] != 0 || data[11] != 0 || data[12] != 0) {
        return {};
      }
      ihdr = true;
    } else if (TypeIs(type, "IDAT")) {
      if (idat_state == 2 || !CrcHolds(type, length)) return {};
      idat_state = 1;
      stream.insert(stream.end(), data, data + length);
    } else if (TypeIs(type, "IEND")) {
      if (length != 0 || !CrcHolds(type, length)) return {};
      iend = true;
    } else {
      if (critical) return {};  // PLTE, or one this path does not know
      if (idat_state == 1) idat_state = 2;
    }
    pos += 12 + static_cast<std::size_t>(length);
  }
  if (!iend || idat_state == 0) return {};
  const std::size_t pixels = static_cast<std::size_t>(width) * height;
  if (pixels > max_pixels || 2 * pixels > max_image_bytes) return {};

  const std::size_t stride = 2 * static_cast<std::size_t>(width);
  const std::size_t expected = static_cast<std::size_t>(height) * (stride + 1);
  thread_local const Decompressor inflater;
  if (inflater.d == nullptr) return {};
  rows.resize(expected);
  std::size_t in_used = 0, out_made = 0;
  if (libdeflate_zlib_decompress_ex(inflater.d, stream.data(), stream.size(), rows.data(), expected,
                                    &in_used, &out_made) != LIBDEFLATE_SUCCESS ||
      out_made != expected || in_used != stream.size()) {
    return {};
  }
  if (!Unfilter(rows.data(), stride, height)) return {};
  cv::Mat image(static_cast<int>(height), static_cast<int>(width), CV_16UC1);
  for (std::size_t r = 0; r < height; ++r) {
    const std::uint8_t* in = rows.data() + r * (stride + 1) + 1;
    auto* out = image.ptr<std::uint16_t>(static_cast<int>(r));
    for (std::size_t c = 0; c < width; ++c) {
      out[c] = static_cast<std::uint16_t>((in[2 * c] << 8) | in[2 * c + 1]);
    }
  }
  return image;
}

}  // namespace headway::io::internal
