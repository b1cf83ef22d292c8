#include "headway/io/image_io.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "headway/core/rgbd_frames.hpp"
#include "test_helpers.hpp"

namespace headway::io {
namespace {

using testing::TempDir;

// Identical size, type and every sample.
void ExpectSameImage(const cv::Mat& a, const cv::Mat& b, const std::string& what) {
  ASSERT_FALSE(a.empty()) << what;
  ASSERT_EQ(a.size(), b.size()) << what;
  ASSERT_EQ(a.type(), b.type()) << what;
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0) << what;
}

// The first file (sorted) in a folder.
std::filesystem::path FirstFile(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files.empty() ? std::filesystem::path() : files.front();
}

void WriteBytes(const std::filesystem::path& file, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(file, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

void ExpectSameAsOpenCv(const std::filesystem::path& file) {
  const std::pair<ImageMode, int> modes[] = {{ImageMode::kGray, cv::IMREAD_GRAYSCALE},
                                             {ImageMode::kColor, cv::IMREAD_COLOR},
                                             {ImageMode::kUnchanged, cv::IMREAD_UNCHANGED}};
  for (const auto& [mode, flag] : modes) {
    ExpectSameImage(ReadImage(file, mode), cv::imread(file.string(), flag),
                    file.string() + " mode " + std::to_string(flag));
  }
}

TEST(ImageIo, ReadsRealTumPngsAsOpenCvDoes) {
  HEADWAY_REQUIRE_DATA(tum, "tum/rgbd_dataset_freiburg1_desk_excerpt9");
  ExpectSameAsOpenCv(FirstFile(tum / "rgb"));    // 8-bit colour
  ExpectSameAsOpenCv(FirstFile(tum / "depth"));  // 16-bit depth
}

TEST(ImageIo, ReadsRealSevenScenesJpegsAsOpenCvDoes) {
  HEADWAY_REQUIRE_DATA(scenes, "rgbd/7scenes_0000_0599");
  ExpectSameAsOpenCv(FirstFile(scenes / "rgb"));    // JPEG colour
  ExpectSameAsOpenCv(FirstFile(scenes / "depth"));  // 16-bit PNG depth
}

TEST(ImageIo, PngRoundTripsEveryWrittenType) {
  TempDir dir;
  cv::RNG rng(7);
  for (const int type : {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1}) {
    cv::Mat image(37, 53, type);
    rng.fill(image, cv::RNG::UNIFORM, 0, type == CV_16UC1 ? 65536 : 256);
    for (const auto strategy : {PngStrategy::kDefault, PngStrategy::kUpRows,
                                PngStrategy::kHuffmanOnly, PngStrategy::kRle}) {
      const auto file = dir / "image.png";
      WriteBytes(file, EncodePng(image, 1, strategy));
      ExpectSameImage(ReadImage(file, ImageMode::kUnchanged), image, "own reader");
      ExpectSameImage(cv::imread(file.string(), cv::IMREAD_UNCHANGED), image, "OpenCV's reader");
    }
  }
  EXPECT_THROW(EncodePng(cv::Mat(4, 4, CV_32FC1)), std::invalid_argument);
  EXPECT_THROW(EncodePng(cv::Mat(4, 4, CV_16UC3)), std::invalid_argument);
  EXPECT_THROW(EncodePng(cv::Mat(4, 4, CV_8UC1), 10), std::invalid_argument);
}

// A colour frame held in memory (core::RgbdImages) has the grey levels its PNG file gives, so
// the stages find the same features in both; the conversions between cv::Mat and core::Image
// keep every sample.
TEST(ImageIo, InMemoryGreyEqualsThePngsGrey) {
  TempDir dir;
  cv::Mat colour(61, 83, CV_8UC3);
  cv::RNG(5).fill(colour, cv::RNG::UNIFORM, 0, 256);
  const cv::Mat depth(61, 83, CV_16UC1, cv::Scalar(1234));
  WriteBytes(dir / "c.png", EncodePng(colour, 1, PngStrategy::kHuffmanOnly));
  const cv::Mat from_file = ReadImage(dir / "c.png", ImageMode::kGray);
  core::RgbdImages frames;
  frames.Add({0.5, ToColorImage(colour), ToDepthImage(depth)});
  const core::GrayImage grey = frames.Gray(0);
  ASSERT_EQ(grey.width, from_file.cols);
  ASSERT_EQ(grey.height, from_file.rows);
  int differ = 0;
  for (int v = 0; v < grey.height; ++v) {
    for (int u = 0; u < grey.width; ++u) differ += grey.Row(v)[u] != from_file.at<uchar>(v, u);
  }
  EXPECT_EQ(differ, 0);
  EXPECT_EQ(frames.Depth(0).data, ToDepthImage(depth).data);
  EXPECT_THROW(ToColorImage(depth), std::invalid_argument);
}

TEST(ImageIo, PngOfOtherLayoutsReadsAsOpenCvDoes) {
  // Gray+alpha, palette, 1-bit and 16-bit colour files, written by OpenCV or by hand.
  TempDir dir;
  cv::RNG rng(3);
  cv::Mat colour16(20, 30, CV_16UC3);
  rng.fill(colour16, cv::RNG::UNIFORM, 0, 65536);
  cv::imwrite((dir / "c16.png").string(), colour16);
  ExpectSameAsOpenCv(dir / "c16.png");
  cv::Mat bgra(20, 30, CV_8UC4);
  rng.fill(bgra, cv::RNG::UNIFORM, 0, 256);
  cv::imwrite((dir / "bgra.png").string(), bgra);
  ExpectSameAsOpenCv(dir / "bgra.png");
  cv::Mat bilevel(20, 30, CV_8UC1);
  rng.fill(bilevel, cv::RNG::UNIFORM, 0, 2);
  bilevel *= 255;
  cv::imwrite((dir / "bilevel.png").string(), bilevel, {cv::IMWRITE_PNG_BILEVEL, 1});
  ExpectSameAsOpenCv(dir / "bilevel.png");
}

TEST(ImageIo, PgmRoundTripAndPpm) {
  TempDir dir;
  cv::Mat gray(5, 7, CV_8UC1);
  cv::randu(gray, 0, 256);
  WriteBytes(dir / "map.pgm", EncodePgm(gray));
  ExpectSameAsOpenCv(dir / "map.pgm");
  ExpectSameImage(ReadImage(dir / "map.pgm", ImageMode::kUnchanged), gray, "PGM");
  // A header with a comment, as map_saver and GIMP write.
  testing::WriteText(dir / "c.pgm", std::string("P5\n# made by hand\n2 1\n255\n") + "\x05\x07");
  const cv::Mat c = ReadImage(dir / "c.pgm", ImageMode::kUnchanged);
  ASSERT_EQ(c.cols, 2);
  EXPECT_EQ(c.at<std::uint8_t>(0, 1), 7);
  cv::Mat bgr(4, 6, CV_8UC3);
  cv::randu(bgr, 0, 256);
  cv::imwrite((dir / "c.ppm").string(), bgr, {cv::IMWRITE_PXM_BINARY, 1});
  ExpectSameAsOpenCv(dir / "c.ppm");
  EXPECT_THROW(EncodePgm(bgr), std::invalid_argument);
}

TEST(ImageIo, MissingTruncatedAndCorruptFilesReadEmpty) {
  TempDir dir;
  EXPECT_TRUE(ReadImage(dir / "none.png", ImageMode::kColor).empty());
  testing::WriteText(dir / "text.png", "not an image\n");
  EXPECT_TRUE(ReadImage(dir / "text.png", ImageMode::kColor).empty());
  cv::Mat image(40, 40, CV_8UC3, cv::Scalar(1, 2, 3));
  std::vector<std::uint8_t> png = EncodePng(image);
  png.resize(png.size() / 2);
  WriteBytes(dir / "half.png", png);
  EXPECT_TRUE(ReadImage(dir / "half.png", ImageMode::kUnchanged).empty());
  std::vector<std::uint8_t> jpeg;
  cv::imencode(".jpg", image, jpeg);
  jpeg.resize(20);
  WriteBytes(dir / "cut.jpg", jpeg);
  EXPECT_TRUE(ReadImage(dir / "cut.jpg", ImageMode::kGray).empty());
  testing::WriteText(dir / "short.pgm", "P5\n100 100\n255\nabc");
  EXPECT_TRUE(ReadImage(dir / "short.pgm", ImageMode::kGray).empty());
  // A header claiming a huge image in a tiny file is rejected before allocating it.
  std::vector<std::uint8_t> huge = EncodePng(cv::Mat(1, 1, CV_8UC1, cv::Scalar(0)));
  huge[16] = 0x00, huge[17] = 0x01, huge[18] = 0x00, huge[19] = 0x00;  // width 65536
  huge[20] = 0x00, huge[21] = 0x01, huge[22] = 0x00, huge[23] = 0x00;  // height 65536
  WriteBytes(dir / "huge.png", huge);
  EXPECT_TRUE(ReadImage(dir / "huge.png", ImageMode::kGray).empty());
}

}  // namespace
}  // namespace headway::io
