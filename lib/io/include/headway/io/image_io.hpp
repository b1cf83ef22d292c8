#pragma once
// Image files: PNG (libpng), JPEG (libjpeg-turbo) and binary PGM/PPM, read into cv::Mat the way
// cv::imread reads them, and PNG/PGM encoding. Headway does not link OpenCV's imgcodecs: it pulls
// in GDAL and some 140 shared libraries whose loading cost 0.13 s at the start of every command.

#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <vector>

#include "headway/core/image.hpp"

namespace headway::io {

// As cv::IMREAD_GRAYSCALE, cv::IMREAD_COLOR and cv::IMREAD_UNCHANGED.
enum class ImageMode {
  kGray,       // 8-bit, 1 channel (colour PNG: 0.299 R + 0.587 G + 0.114 B; JPEG: its luma)
  kColor,      // 8-bit, 3 channels, BGR
  kUnchanged,  // as stored: 1, 3 (BGR) or 4 (BGRA) channels, 8 or 16 bits (depth images)
};

// Reads a PNG, JPEG or binary PGM/PPM (P5/P6) file, recognised by its first bytes. Returns an empty
// Mat when the file is missing, of another format, truncated or corrupt: the caller names the
// file in its error, as with cv::imread. A JPEG's EXIF orientation is not applied.
cv::Mat ReadImage(const std::filesystem::path& file, ImageMode mode);

// Copies of OpenCV images as the stages' images (core/image.hpp); throws std::invalid_argument
// when the type differs (CV_8UC1, CV_8UC3 BGR, CV_16UC1).
core::GrayImage ToGrayImage(const cv::Mat& image);
core::ColorImage ToColorImage(const cv::Mat& image);
core::DepthImage ToDepthImage(const cv::Mat& image);

// zlib strategies and row filters for PNG: kDefault (libpng's adaptive choice among the five
// filters each row), kUpRows drawings (every row filtered Up: maps, plots and costmaps of the
// shared and simulated data within -1 .. +17 % of kDefault's size at level 6, in half its time:
// a 1000 x 800 ATE plot 7.5 against 16 ms), kHuffmanOnly noisy camera images (as small as
// deflate level 1, faster), kRle depth images.
enum class PngStrategy { kDefault, kUpRows, kHuffmanOnly, kRle };

// PNG bytes of an 8-bit image with 1, 3 (BGR) or 4 (BGRA) channels, or a 16-bit 1-channel image.
// compression is zlib's level, 0-9. Throws std::invalid_argument for any other image type.
std::vector<std::uint8_t> EncodePng(const cv::Mat& image, int compression = 1,
                                    PngStrategy strategy = PngStrategy::kDefault);

// PNG bytes of a picture for people (maps, plots, reports): zlib level 6, the usual trade of
// size against time for drawings, rows filtered Up (kUpRows).
std::vector<std::uint8_t> EncodePicture(const cv::Mat& image);

// Binary PGM (P5, maxval 255) bytes of an 8-bit 1-channel image, top row first. Throws
// std::invalid_argument for any other image type.
std::vector<std::uint8_t> EncodePgm(const cv::Mat& image);

}  // namespace headway::io
