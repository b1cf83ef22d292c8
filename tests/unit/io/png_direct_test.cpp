// The direct PNG path (lib/io/src/png_direct.hpp) against OpenCV's own PNG reader (libpng):
// every real depth and colour PNG of the shared data, each of PNG's five row filters, and the
// files it must leave to libpng (which then reads them as before).
#include "png_direct.hpp"

#include <gtest/gtest.h>
#include <png.h>
#include <zlib.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "headway/io/image_io.hpp"
#include "test_helpers.hpp"

namespace headway::io {
namespace {

constexpr std::size_t kLimit = std::size_t{1} << 30;

std::vector<std::uint8_t> Bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void ExpectSame(const cv::Mat& a, const cv::Mat& b, const std::string& what) {
  ASSERT_FALSE(a.empty()) << what;
  ASSERT_EQ(a.size(), b.size()) << what;
  ASSERT_EQ(a.type(), b.type()) << what;
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0) << what;
}

void PngWrite(png_structp png, png_bytep in, png_size_t n) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(png_get_io_ptr(png));
  out->insert(out->end(), in, in + n);
}
void PngFlush(png_structp) {}

// A 16-bit greyscale PNG written by libpng with only `filters` allowed (PNG_FILTER_*),
// `interlace` as asked.
std::vector<std::uint8_t> Encode(const cv::Mat& image, int filters, bool interlace = false,
                                 int bit_depth = 16, bool gamma = false) {
  std::vector<std::uint8_t> out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    ADD_FAILURE() << "libpng failed";
    return {};
  }
  png_set_write_fn(png, &out, PngWrite, PngFlush);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, filters);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.cols),
               static_cast<png_uint_32>(image.rows), bit_depth,
               image.channels() == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY,
               interlace ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  if (gamma) png_set_gAMA(png, info, 1.0 / 2.2);
  png_write_info(png, info);
  if (bit_depth == 16) png_set_swap(png);
  if (image.channels() == 3) png_set_bgr(png);
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.rows));
  for (int r = 0; r < image.rows; ++r) rows[r] = const_cast<png_bytep>(image.ptr(r));
  png_write_image(png, rows.data());
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return out;
}

// Depth-like samples: smooth surfaces with noise and holes (0), up to 16 bits.
cv::Mat DepthLike(int width, int height, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> noise(-40, 40), hole(0, 30), wide(0, 65535);
  cv::Mat m(height, width, CV_16UC1);
  for (int r = 0; r < height; ++r) {
    for (int c = 0; c < width; ++c) {
      int v = 1500 + 7 * c + 3 * r + noise(rng);
      if (r % 17 == 5) v = wide(rng);  // rows of anything, carries in every filter
      m.at<std::uint16_t>(r, c) = hole(rng) == 0 ? 0 : static_cast<std::uint16_t>(v);
    }
  }
  return m;
}

// ReadImage's modes and OpenCV's flags for them.
const std::pair<ImageMode, int> kModes[] = {{ImageMode::kGray, cv::IMREAD_GRAYSCALE},
                                            {ImageMode::kColor, cv::IMREAD_COLOR},
                                            {ImageMode::kUnchanged, cv::IMREAD_UNCHANGED}};

std::vector<std::filesystem::path> Files(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(PngDirect, EveryRealDepthImageAsOpenCvReadsIt) {
  HEADWAY_REQUIRE_DATA(scenes, "rgbd/7scenes_0000_0599");
  HEADWAY_REQUIRE_DATA(tum, "tum/rgbd_dataset_freiburg1_desk_excerpt9");
  std::size_t n = 0;
  for (const auto& dir : {scenes / "depth", tum / "depth"}) {
    const auto files = Files(dir);
    for (std::size_t i = 0; i < files.size(); i += dir == tum / "depth" ? 1 : 2) {
      const auto& file = files[i];
      const cv::Mat fast =
          internal::DecodePngDirect(Bytes(file), ImageMode::kUnchanged, kLimit, kLimit);
      ExpectSame(fast, cv::imread(file.string(), cv::IMREAD_UNCHANGED), file.string());
      ++n;
    }
  }
  EXPECT_EQ(n, 309u);  // every 2nd of 7-Scenes' 600 (gAMA, cHRM; mostly Paeth), TUM's 9 (Sub)
  // TUM's colour (8-bit RGB, Sub) in every mode, grey by libpng's own weights.
  for (const auto& file : Files(tum / "rgb")) {
    for (const auto& [mode, flag] : kModes) {
      ExpectSame(internal::DecodePngDirect(Bytes(file), mode, kLimit, kLimit),
                 cv::imread(file.string(), flag), file.string() + " " + std::to_string(flag));
    }
  }
}

TEST(PngDirect, ColourInEveryModeAndFilterAsOpenCvReadsIt) {
  std::mt19937 rng(8);
  cv::Mat image(37, 53, CV_8UC3);
  cv::randu(image, 0, 256);
  for (int r = 0; r < 10; ++r) {  // grey pixels too: libpng copies them rather than weighing
    for (int c = 0; c < 53; ++c)
      image.at<cv::Vec3b>(r, c) = cv::Vec3b::all(static_cast<uchar>(rng()));
  }
  for (int filter : {PNG_FILTER_NONE, PNG_FILTER_SUB, PNG_FILTER_UP, PNG_FILTER_AVG,
                     PNG_FILTER_PAETH, PNG_ALL_FILTERS}) {
    const std::vector<std::uint8_t> png = Encode(image, filter, false, 8);
    for (const auto& [mode, flag] : kModes) {
      ExpectSame(internal::DecodePngDirect(png, mode, kLimit, kLimit), cv::imdecode(png, flag),
                 std::to_string(filter) + " " + std::to_string(flag));
    }
  }
  // With a gAMA chunk libpng converts to grey through gamma: left to it; colour is the same.
  const std::vector<std::uint8_t> gamma = Encode(image, PNG_ALL_FILTERS, false, 8, true);
  EXPECT_TRUE(internal::DecodePngDirect(gamma, ImageMode::kGray, kLimit, kLimit).empty());
  ExpectSame(internal::DecodePngDirect(gamma, ImageMode::kColor, kLimit, kLimit),
             cv::imdecode(gamma, cv::IMREAD_COLOR), "gamma, colour");
  // 16-bit depth is read only as it is stored (libpng strips it to 8 bits for grey or colour).
  const std::vector<std::uint8_t> depth = Encode(DepthLike(8, 8, 9), PNG_ALL_FILTERS);
  EXPECT_TRUE(internal::DecodePngDirect(depth, ImageMode::kGray, kLimit, kLimit).empty());
  EXPECT_TRUE(internal::DecodePngDirect(depth, ImageMode::kColor, kLimit, kLimit).empty());
}

TEST(PngDirect, EachFilterAsOpenCvReadsIt) {
  const cv::Mat image = DepthLike(97, 61, 3);  // odd sizes: no row is a multiple of anything
  const std::pair<int, const char*> filters[] = {
      {PNG_FILTER_NONE, "none"},   {PNG_FILTER_SUB, "sub"},     {PNG_FILTER_UP, "up"},
      {PNG_FILTER_AVG, "average"}, {PNG_FILTER_PAETH, "paeth"}, {PNG_ALL_FILTERS, "adaptive"}};
  for (const auto& [filter, name] : filters) {
    const std::vector<std::uint8_t> png = Encode(image, filter);
    const cv::Mat fast = internal::DecodePngDirect(png, ImageMode::kUnchanged, kLimit, kLimit);
    ExpectSame(fast, image, name);
    ExpectSame(fast, cv::imdecode(png, cv::IMREAD_UNCHANGED), name);
  }
  // One column, one row.
  for (const cv::Mat& thin : {DepthLike(1, 9, 4), DepthLike(9, 1, 5)}) {
    ExpectSame(internal::DecodePngDirect(Encode(thin, PNG_ALL_FILTERS), ImageMode::kUnchanged,
                                         kLimit, kLimit),
               thin, "thin");
  }
}

TEST(PngDirect, LeavesOtherAndDamagedFilesToLibpng) {
  const cv::Mat image = DepthLike(40, 30, 6);
  const std::vector<std::uint8_t> good = Encode(image, PNG_ALL_FILTERS);
  ASSERT_FALSE(internal::DecodePngDirect(good, ImageMode::kUnchanged, kLimit, kLimit).empty());
  auto empty = [](const std::vector<std::uint8_t>& png) {
    return internal::DecodePngDirect(png, ImageMode::kUnchanged, kLimit, kLimit).empty();
  };
  EXPECT_TRUE(empty(Encode(image, PNG_ALL_FILTERS, true)));  // interlaced
  cv::Mat eight;
  image.convertTo(eight, CV_8U, 1.0 / 256);
  EXPECT_TRUE(empty(Encode(eight, PNG_ALL_FILTERS, false, 8)));                   // 8-bit
  EXPECT_TRUE(empty(EncodePng(cv::Mat(4, 4, CV_8UC4, cv::Scalar(1, 2, 3, 4)))));  // RGBA
  // Truncated anywhere: no IEND, a chunk past the end, or the stream cut.
  for (std::size_t keep : {good.size() - 12, good.size() - 20, good.size() / 2, std::size_t{40}}) {
    EXPECT_TRUE(empty(std::vector<std::uint8_t>(good.begin(), good.begin() + keep))) << keep;
  }
  // A flipped bit in the image data: its CRC no longer holds; libpng refuses it too.
  std::vector<std::uint8_t> flipped = good;
  flipped[8 + 25 + 8 + 5] ^= 0x10;  // inside the first IDAT's data
  EXPECT_TRUE(empty(flipped));
  testing::TempDir dir;
  {
    std::ofstream out(dir / "flipped.png", std::ios::binary);
    out.write(reinterpret_cast<const char*>(flipped.data()),
              static_cast<std::streamsize>(flipped.size()));
  }
  EXPECT_TRUE(ReadImage(dir / "flipped.png", ImageMode::kUnchanged).empty());
  // A header beyond the caller's bounds is not allocated.
  EXPECT_TRUE(internal::DecodePngDirect(good, ImageMode::kUnchanged, 40 * 30 - 1, kLimit).empty());
  EXPECT_TRUE(
      internal::DecodePngDirect(good, ImageMode::kUnchanged, kLimit, 2 * 40 * 30 - 1).empty());
  // Made by hand, CRCs right: a row of filter type 5, refused as libpng refuses it; the same
  // row with type 1 (Sub) decodes; a PLTE chunk (critical, unknown here) is left to libpng.
  auto chunk = [](const char* type, const std::vector<std::uint8_t>& data) {
    std::vector<std::uint8_t> c(4 + 4 + data.size() + 4);
    const auto n = static_cast<std::uint32_t>(data.size());
    for (int i = 0; i < 4; ++i) c[i] = static_cast<std::uint8_t>(n >> (24 - 8 * i));
    std::memcpy(c.data() + 4, type, 4);
    std::copy(data.begin(), data.end(), c.begin() + 8);
    const uLong crc = crc32(0L, c.data() + 4, static_cast<uInt>(4 + data.size()));
    for (int i = 0; i < 4; ++i)
      c[8 + data.size() + i] = static_cast<std::uint8_t>(crc >> (24 - 8 * i));
    return c;
  };
  auto made = [&](std::uint8_t filter, bool palette) {
    std::vector<std::uint8_t> png{137, 80, 78, 71, 13, 10, 26, 10};
    const std::vector<std::uint8_t> ihdr{0, 0, 0, 4, 0, 0, 0, 1, 16, 0, 0, 0, 0};  // 4 x 1
    const std::vector<std::uint8_t> row{filter, 0, 1, 0, 2, 0, 3, 0, 4};
    std::vector<std::uint8_t> z(compressBound(row.size()));
    uLongf z_size = z.size();
    compress(z.data(), &z_size, row.data(), row.size());
    z.resize(z_size);
    for (const auto& c :
         {chunk("IHDR", ihdr), palette ? chunk("PLTE", {0, 0, 0}) : std::vector<std::uint8_t>{},
          chunk("IDAT", z), chunk("IEND", {})}) {
      png.insert(png.end(), c.begin(), c.end());
    }
    return png;
  };
  const cv::Mat sub =
      internal::DecodePngDirect(made(1, false), ImageMode::kUnchanged, kLimit, kLimit);
  ASSERT_FALSE(sub.empty());
  EXPECT_EQ(sub.at<std::uint16_t>(0, 3), 1 + 2 + 3 + 4);  // Sub adds the sample before
  EXPECT_TRUE(empty(made(5, false)));
  EXPECT_TRUE(cv::imdecode(made(5, false), cv::IMREAD_UNCHANGED).empty());
  EXPECT_TRUE(empty(made(1, true)));
}

}  // namespace
}  // namespace headway::io
