#include "headway/io/image_io.hpp"

#include <jpeglib.h>
#include <png.h>
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

#include "png_direct.hpp"

namespace headway::io {
namespace {

// A decoded image may not exceed this many pixels, nor what its file could hold: deflate
// compresses at most about 1032:1, so a PNG claiming more is corrupt (and a fuzzed header cannot
// make us allocate gigabytes).
constexpr std::size_t kMaxPixels = std::size_t{1} << 26;
constexpr std::size_t kMaxDeflateRatio = 1040;

using internal::ByteSpan;

// The file's bytes in a buffer kept per thread (valid until the thread's next call): a fresh
// zero-filled vector for every frame cost its memset and page faults. Empty when the file cannot
// be read.
ByteSpan ReadFileBytes(const std::filesystem::path& file) {
  thread_local std::unique_ptr<std::uint8_t[]> buffer;
  thread_local std::size_t capacity = 0;
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  if (!in) return {};
  const std::streamoff size = in.tellg();
  if (size <= 0) return {};
  const auto n = static_cast<std::size_t>(size);
  if (n > capacity) {
    buffer.reset(new std::uint8_t[n]);
    capacity = n;
  }
  in.seekg(0);
  if (!in.read(reinterpret_cast<char*>(buffer.get()), size)) return {};
  return {buffer.get(), n};
}

bool StartsWith(ByteSpan bytes, std::initializer_list<std::uint8_t> magic) {
  return bytes.size() >= magic.size() && std::equal(magic.begin(), magic.end(), bytes.begin());
}

// ---- PNG ----------------------------------------------------------------------------------

struct PngSource {
  const std::uint8_t* data;
  std::size_t size;
  std::size_t pos;
};

void PngRead(png_structp png, png_bytep out, png_size_t n) {
  auto* s = static_cast<PngSource*>(png_get_io_ptr(png));
  if (n > s->size - s->pos) png_error(png, "truncated");
  std::memcpy(out, s->data + s->pos, n);
  s->pos += n;
}

void PngWrite(png_structp png, png_bytep in, png_size_t n) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(png_get_io_ptr(png));
  out->insert(out->end(), in, in + n);
}

void PngFlush(png_structp) {}
[[noreturn]] void PngError(png_structp png, png_const_charp) { png_longjmp(png, 1); }
void PngWarning(png_structp, png_const_charp) {}

// State that survives a longjmp out of libpng: on the heap, set up before setjmp.
struct PngState {
  cv::Mat image;
  std::vector<png_bytep> rows;
};

cv::Mat DecodePng(ByteSpan bytes, ImageMode mode) {
  // Depth and RGB colour: the same pixels as libpng's, faster (png_direct.hpp); anything else,
  // libpng.
  cv::Mat direct = internal::DecodePngDirect(bytes, mode, kMaxPixels,
                                             kMaxDeflateRatio * bytes.size() + (1u << 20));
  if (!direct.empty()) return direct;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, PngError, PngWarning);
  if (png == nullptr) return {};
  png_infop info = png_create_info_struct(png);
  const auto state = std::make_unique<PngState>();
  PngSource source{bytes.data(), bytes.size(), 0};
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
    return {};
  }
  png_set_read_fn(png, &source, PngRead);
  png_read_info(png, info);
  const png_uint_32 width = png_get_image_width(png, info);
  const png_uint_32 height = png_get_image_height(png, info);
  const int bit_depth = png_get_bit_depth(png, info);
  const int color_type = png_get_color_type(png, info);
  const bool has_trns = png_get_valid(png, info, PNG_INFO_tRNS) != 0;

  // Channels as cv::imread gives them.
  int channels = 1;
  if (mode == ImageMode::kColor) {
    channels = 3;
  } else if (mode == ImageMode::kUnchanged) {
    if (color_type == PNG_COLOR_TYPE_RGB) channels = 3;
    if (color_type == PNG_COLOR_TYPE_RGB_ALPHA || color_type == PNG_COLOR_TYPE_GRAY_ALPHA) {
      channels = 4;
    }
    if (color_type == PNG_COLOR_TYPE_PALETTE) channels = has_trns ? 4 : 3;
  }
  const bool sixteen = bit_depth == 16 && mode == ImageMode::kUnchanged;
  const std::size_t pixels = static_cast<std::size_t>(width) * height;
  if (pixels > kMaxPixels ||
      pixels * channels * (sixteen ? 2 : 1) > kMaxDeflateRatio * bytes.size() + (1u << 20)) {
    png_destroy_read_struct(&png, &info, nullptr);
    return {};
  }

  if (bit_depth == 16) {
    if (sixteen) {
      png_set_swap(png);  // PNG stores 16-bit samples big-endian
    } else {
      png_set_strip_16(png);
    }
  }
  if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if ((color_type & PNG_COLOR_MASK_COLOR) == 0 && bit_depth < 8) {
    png_set_expand_gray_1_2_4_to_8(png);
  }
  if (channels == 4) {
    if (has_trns) png_set_tRNS_to_alpha(png);
  } else {
    png_set_strip_alpha(png);
  }
  if (channels == 1) {
    if (color_type & PNG_COLOR_MASK_COLOR) png_set_rgb_to_gray(png, 1, 0.299, 0.587);
  } else {
    if ((color_type & PNG_COLOR_MASK_COLOR) == 0) png_set_gray_to_rgb(png);
    png_set_bgr(png);
  }
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  if (static_cast<int>(png_get_channels(png, info)) != channels ||
      png_get_rowbytes(png, info) !=
          static_cast<std::size_t>(width) * channels * (sixteen ? 2 : 1)) {
    png_destroy_read_struct(&png, &info, nullptr);
    return {};
  }
  state->image.create(static_cast<int>(height), static_cast<int>(width),
                      CV_MAKETYPE(sixteen ? CV_16U : CV_8U, channels));
  state->rows.resize(height);
  for (png_uint_32 r = 0; r < height; ++r) state->rows[r] = state->image.ptr(static_cast<int>(r));
  png_read_image(png, state->rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return state->image;
}

// ---- JPEG ---------------------------------------------------------------------------------

struct JpegState {
  jpeg_decompress_struct cinfo;
  jpeg_error_mgr error;
  std::jmp_buf jump;
  cv::Mat image;
};

[[noreturn]] void JpegErrorExit(j_common_ptr cinfo) {
  auto* state = static_cast<JpegState*>(cinfo->client_data);
  std::longjmp(state->jump, 1);
}
void JpegMessage(j_common_ptr) {}

cv::Mat DecodeJpeg(ByteSpan bytes, ImageMode mode) {
  const auto state = std::make_unique<JpegState>();
  jpeg_decompress_struct& cinfo = state->cinfo;
  cinfo.err = jpeg_std_error(&state->error);
  state->error.error_exit = JpegErrorExit;
  state->error.output_message = JpegMessage;
  cinfo.client_data = state.get();
  if (setjmp(state->jump)) {
    jpeg_destroy_decompress(&cinfo);
    return {};
  }
  jpeg_create_decompress(&cinfo);
  jpeg_mem_src(&cinfo, bytes.data(), static_cast<unsigned long>(bytes.size()));
  jpeg_read_header(&cinfo, TRUE);
  if (cinfo.num_components != 1 && cinfo.num_components != 3) {  // CMYK / YCCK: not supported
    jpeg_destroy_decompress(&cinfo);
    return {};
  }
  const bool gray =
      mode == ImageMode::kGray || (mode == ImageMode::kUnchanged && cinfo.num_components == 1);
  cinfo.out_color_space = gray ? JCS_GRAYSCALE : JCS_EXT_BGR;
  if (static_cast<std::size_t>(cinfo.image_width) * cinfo.image_height > kMaxPixels) {
    jpeg_destroy_decompress(&cinfo);
    return {};
  }
  jpeg_start_decompress(&cinfo);
  state->image.create(static_cast<int>(cinfo.output_height), static_cast<int>(cinfo.output_width),
                      CV_8UC(cinfo.output_components));
  while (cinfo.output_scanline < cinfo.output_height) {
    JSAMPROW row = state->image.ptr(static_cast<int>(cinfo.output_scanline));
    jpeg_read_scanlines(&cinfo, &row, 1);
  }
  jpeg_finish_decompress(&cinfo);
  jpeg_destroy_decompress(&cinfo);
  return state->image;
}

// ---- PGM / PPM ----------------------------------------------------------------------------

// Next header integer after whitespace and '#' comments; -1 when there is none.
long PnmHeaderInt(ByteSpan bytes, std::size_t& pos) {
  while (pos < bytes.size()) {
    if (bytes[pos] == '#') {
      while (pos < bytes.size() && bytes[pos] != '\n') ++pos;
    } else if (std::isspace(bytes[pos])) {
      ++pos;
    } else {
      break;
    }
  }
  long value = 0;
  int digits = 0;
  while (pos < bytes.size() && std::isdigit(bytes[pos]) && digits < 9) {
    value = value * 10 + (bytes[pos++] - '0');
    ++digits;
  }
  return digits > 0 ? value : -1;
}

cv::Mat DecodePnm(ByteSpan bytes, ImageMode mode) {
  const int channels = bytes[1] == '6' ? 3 : 1;
  std::size_t pos = 2;
  const long width = PnmHeaderInt(bytes, pos);
  const long height = PnmHeaderInt(bytes, pos);
  const long maxval = PnmHeaderInt(bytes, pos);
  if (width <= 0 || height <= 0 || maxval <= 0 || maxval > 65535 || pos >= bytes.size() ||
      !std::isspace(bytes[pos])) {
    return {};
  }
  ++pos;  // the single whitespace before the samples
  const int sample_bytes = maxval > 255 ? 2 : 1;
  const std::size_t pixels = static_cast<std::size_t>(width) * height;
  if (pixels > kMaxPixels || bytes.size() - pos < pixels * channels * sample_bytes) return {};
  cv::Mat image(static_cast<int>(height), static_cast<int>(width),
                CV_MAKETYPE(sample_bytes == 2 ? CV_16U : CV_8U, channels));
  const std::uint8_t* in = bytes.data() + pos;
  for (int r = 0; r < image.rows; ++r) {
    const std::size_t n = static_cast<std::size_t>(image.cols) * channels;
    if (sample_bytes == 1) {
      std::memcpy(image.ptr(r), in, n);
    } else {
      auto* out = image.ptr<std::uint16_t>(r);
      for (std::size_t i = 0; i < n; ++i)
        out[i] = static_cast<std::uint16_t>(in[2 * i] << 8 | in[2 * i + 1]);
    }
    in += n * sample_bytes;
  }
  if (channels == 3) cv::cvtColor(image, image, cv::COLOR_RGB2BGR);
  if (mode == ImageMode::kUnchanged) return image;
  if (image.depth() == CV_16U) image.convertTo(image, CV_8U, 1.0 / 256.0);
  if (mode == ImageMode::kGray && channels == 3) cv::cvtColor(image, image, cv::COLOR_BGR2GRAY);
  if (mode == ImageMode::kColor && channels == 1) cv::cvtColor(image, image, cv::COLOR_GRAY2BGR);
  return image;
}

}  // namespace

cv::Mat ReadImage(const std::filesystem::path& file, ImageMode mode) {
  const ByteSpan bytes = ReadFileBytes(file);
  if (StartsWith(bytes, {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'}))
    return DecodePng(bytes, mode);
  if (StartsWith(bytes, {0xff, 0xd8, 0xff})) return DecodeJpeg(bytes, mode);
  if (StartsWith(bytes, {'P', '5'}) || StartsWith(bytes, {'P', '6'})) return DecodePnm(bytes, mode);
  return {};
}

std::vector<std::uint8_t> EncodePng(const cv::Mat& image, int compression, PngStrategy strategy) {
  const int channels = image.channels();
  const bool sixteen = image.depth() == CV_16U;
  if (image.empty() || !(image.depth() == CV_8U || (sixteen && channels == 1)) ||
      !(channels == 1 || channels == 3 || channels == 4)) {
    throw std::invalid_argument(
        "EncodePng: needs an 8-bit 1/3/4-channel or a 16-bit 1-channel image");
  }
  if (compression < 0 || compression > 9) {
    throw std::invalid_argument("EncodePng: compression must be 0-9");
  }
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, PngError, PngWarning);
  if (png == nullptr) throw std::runtime_error("EncodePng: out of memory");
  png_infop info = png_create_info_struct(png);
  auto out = std::make_unique<std::vector<std::uint8_t>>();
  auto rows = std::make_unique<std::vector<png_bytep>>(static_cast<std::size_t>(image.rows));
  for (int r = 0; r < image.rows; ++r) (*rows)[r] = const_cast<png_bytep>(image.ptr(r));
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, info ? &info : nullptr);
    throw std::runtime_error("EncodePng: libpng failed");
  }
  png_set_write_fn(png, out.get(), PngWrite, PngFlush);
  png_set_compression_level(png, compression);
  if (strategy == PngStrategy::kUpRows) {
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
  } else if (strategy != PngStrategy::kDefault) {
    png_set_compression_strategy(png, strategy == PngStrategy::kRle ? Z_RLE : Z_HUFFMAN_ONLY);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  }
  const int color_type = channels == 1   ? PNG_COLOR_TYPE_GRAY
                         : channels == 3 ? PNG_COLOR_TYPE_RGB
                                         : PNG_COLOR_TYPE_RGB_ALPHA;
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.cols),
               static_cast<png_uint_32>(image.rows), sixteen ? 16 : 8, color_type,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (channels > 1) png_set_bgr(png);
  if (sixteen) png_set_swap(png);
  png_write_image(png, rows->data());
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return std::move(*out);
}

std::vector<std::uint8_t> EncodePgm(const cv::Mat& image) {
  if (image.empty() || image.type() != CV_8UC1) {
    throw std::invalid_argument("EncodePgm: needs an 8-bit 1-channel image");
  }
  const std::string header =
      "P5\n" + std::to_string(image.cols) + " " + std::to_string(image.rows) + "\n255\n";
  std::vector<std::uint8_t> out(header.begin(), header.end());
  out.reserve(header.size() + image.total());
  for (int r = 0; r < image.rows; ++r)
    out.insert(out.end(), image.ptr(r), image.ptr(r) + image.cols);
  return out;
}

std::vector<std::uint8_t> EncodePicture(const cv::Mat& image) {
  return EncodePng(image, 6, PngStrategy::kUpRows);
}

namespace {

template <typename Image>
Image CopyMat(const cv::Mat& m, int type, const char* name) {
  if (m.type() != type) {
    throw std::invalid_argument(std::string("not ") + name + " image: OpenCV type " +
                                std::to_string(m.type()));
  }
  Image out;
  out.width = m.cols;
  out.height = m.rows;
  out.data.resize(static_cast<std::size_t>(m.cols) * m.rows * m.channels());
  const std::size_t row = static_cast<std::size_t>(m.cols) * m.channels();
  for (int v = 0; v < m.rows; ++v) {
    const auto* in = m.ptr<typename decltype(out.data)::value_type>(v);
    std::copy(in, in + row, out.Row(v));
  }
  return out;
}

}  // namespace

core::GrayImage ToGrayImage(const cv::Mat& m) {
  return CopyMat<core::GrayImage>(m, CV_8UC1, "an 8-bit grey");
}
core::ColorImage ToColorImage(const cv::Mat& m) {
  return CopyMat<core::ColorImage>(m, CV_8UC3, "an 8-bit colour");
}
core::DepthImage ToDepthImage(const cv::Mat& m) {
  return CopyMat<core::DepthImage>(m, CV_16UC1, "a 16-bit depth");
}

}  // namespace headway::io
