#include "png_direct.hpp"

#include <libdeflate.h>

#include <cstdlib>
#include <cstring>

namespace headway::io::internal {
namespace {

constexpr std::uint8_t kSignature[8] = {137, 80, 78, 71, 13, 10, 26, 10};
constexpr std::uint32_t kMaxChunk = 0x7fffffffu;  // PNG's limit on a chunk's length
constexpr std::uint32_t kMaxSide = 1000000;       // libpng's default user width/height limit
// libpng's png_set_rgb_to_gray(png, 1, 0.299, 0.587) as its 15-bit fixed-point weights:
// 29900 * 32768 / 100000 and 58700 * 32768 / 100000 truncated, blue the rest of 32768.
constexpr int kRedWeight = 9797, kGreenWeight = 19234, kBlueWeight = 32768 - 9797 - 19234;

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

// Reverses the row filters in place, `bpp` bytes a pixel: `rows` holds `height` rows of a
// filter byte then `stride` bytes. False on a filter type beyond 4.
template <std::size_t bpp>
bool Unfilter(std::uint8_t* rows, std::size_t stride, std::size_t height) {
  const std::vector<std::uint8_t> zero(stride, 0);
  const std::uint8_t* prev = zero.data();
  for (std::size_t r = 0; r < height; ++r) {
    std::uint8_t* row = rows + r * (stride + 1);
    std::uint8_t* x = row + 1;
    switch (row[0]) {
      case 0:
        break;
      case 1:  // Sub
        for (std::size_t i = bpp; i < stride; ++i) {
          x[i] = static_cast<std::uint8_t>(x[i] + x[i - bpp]);
        }
        break;
      case 2:  // Up
        for (std::size_t i = 0; i < stride; ++i) x[i] = static_cast<std::uint8_t>(x[i] + prev[i]);
        break;
      case 3:  // Average
        for (std::size_t i = 0; i < bpp; ++i) {
          x[i] = static_cast<std::uint8_t>(x[i] + (prev[i] >> 1));
        }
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

cv::Mat DecodePngDirect(ByteSpan bytes, ImageMode mode, std::size_t max_pixels,
                        std::size_t max_image_bytes) {
  const std::uint8_t* p = bytes.data();
  const std::size_t n = bytes.size();
  if (n < 8 + 25 || std::memcmp(p, kSignature, 8) != 0) return {};
  // The concatenated IDAT data and the inflated rows, kept per thread: a fresh 600 kB buffer
  // for every frame costs its page faults, a fifth of the decoding.
  thread_local std::vector<std::uint8_t> stream, rows;
  stream.clear();
  std::size_t pos = 8;
  std::uint32_t width = 0, height = 0;
  int depth = 0, colour = 0;
  bool ihdr = false, iend = false, gamma_chunks = false;
  int idat_state = 0;  // 0 none yet, 1 in the IDAT run, 2 after it
  while (pos + 12 <= n && !iend) {
    const std::uint32_t length = Be32(p + pos);
    const std::uint8_t* type = p + pos + 4;
    if (length > kMaxChunk || length > n - pos - 12) return {};
    const std::uint8_t* data = type + 4;
    if (!ihdr) {
      // IHDR first: 16-bit greyscale or 8-bit RGB, deflate, adaptive filtering, no interlace.
      if (!TypeIs(type, "IHDR") || length != 13 || !CrcHolds(type, length)) return {};
      width = Be32(data);
      height = Be32(data + 4);
      depth = data[8];
      colour = data[9];
      if (width == 0 || height == 0 || width > kMaxSide || height > kMaxSide) return {};
      if (!((depth == 16 && colour == 0) || (depth == 8 && colour == 2))) return {};
      if (data[10] != 0 || data[11] != 0 || data[12] != 0) return {};
      ihdr = true;
    } else if (TypeIs(type, "IDAT")) {
      if (idat_state == 2 || !CrcHolds(type, length)) return {};
      idat_state = 1;
      stream.insert(stream.end(), data, data + length);
    } else if (TypeIs(type, "IEND")) {
      if (length != 0 || !CrcHolds(type, length)) return {};
      iend = true;
    } else {
      const bool critical = (type[0] & 0x20) == 0;
      if (critical || TypeIs(type, "tRNS")) return {};  // PLTE or unknown; transparency
      gamma_chunks = gamma_chunks || TypeIs(type, "gAMA") || TypeIs(type, "sRGB") ||
                     TypeIs(type, "iCCP") || TypeIs(type, "cHRM");
      if (idat_state == 1) idat_state = 2;
    }
    pos += 12 + static_cast<std::size_t>(length);
  }
  if (!iend || idat_state == 0) return {};
  const bool depth16 = depth == 16;
  if (depth16 ? mode != ImageMode::kUnchanged : (mode == ImageMode::kGray && gamma_chunks)) {
    return {};
  }
  const std::size_t pixels = static_cast<std::size_t>(width) * height;
  const std::size_t out_bytes = pixels * (depth16 ? 2 : mode == ImageMode::kGray ? 1 : 3);
  if (pixels > max_pixels || out_bytes > max_image_bytes) return {};

  const std::size_t stride = (depth16 ? 2 : 3) * static_cast<std::size_t>(width);
  const std::size_t expected = static_cast<std::size_t>(height) * (stride + 1);
  thread_local const Decompressor inflater;
  if (inflater.d == nullptr) return {};
  // Grown, never shrunk: alternating depth and colour frames would zero the difference each time.
  if (rows.size() < expected) rows.resize(expected);
  std::size_t in_used = 0, out_made = 0;
  if (libdeflate_zlib_decompress_ex(inflater.d, stream.data(), stream.size(), rows.data(), expected,
                                    &in_used, &out_made) != LIBDEFLATE_SUCCESS ||
      out_made != expected || in_used != stream.size()) {
    return {};
  }
  if (!(depth16 ? Unfilter<2>(rows.data(), stride, height)
                : Unfilter<3>(rows.data(), stride, height))) {
    return {};
  }
  const int h = static_cast<int>(height), w = static_cast<int>(width);
  cv::Mat image;
  if (depth16) {
    image.create(h, w, CV_16UC1);
    for (int r = 0; r < h; ++r) {
      const std::uint8_t* in = rows.data() + static_cast<std::size_t>(r) * (stride + 1) + 1;
      auto* out = image.ptr<std::uint16_t>(r);
      for (int c = 0; c < w; ++c)
        out[c] = static_cast<std::uint16_t>((in[2 * c] << 8) | in[2 * c + 1]);
    }
  } else if (mode == ImageMode::kGray) {
    image.create(h, w, CV_8UC1);
    for (int r = 0; r < h; ++r) {
      const std::uint8_t* in = rows.data() + static_cast<std::size_t>(r) * (stride + 1) + 1;
      auto* out = image.ptr<std::uint8_t>(r);
      for (int c = 0; c < w; ++c, in += 3) {
        const int red = in[0], green = in[1], blue = in[2];
        out[c] = red == green && red == blue
                     ? static_cast<std::uint8_t>(red)
                     : static_cast<std::uint8_t>(
                           (kRedWeight * red + kGreenWeight * green + kBlueWeight * blue) >> 15);
      }
    }
  } else {
    image.create(h, w, CV_8UC3);
    for (int r = 0; r < h; ++r) {
      const std::uint8_t* in = rows.data() + static_cast<std::size_t>(r) * (stride + 1) + 1;
      auto* out = image.ptr<std::uint8_t>(r);
      for (int c = 0; c < w; ++c, in += 3, out += 3) {
        out[0] = in[2];
        out[1] = in[1];
        out[2] = in[0];
      }
    }
  }
  return image;
}

}  // namespace headway::io::internal
