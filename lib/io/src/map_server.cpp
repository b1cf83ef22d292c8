#include "headway/io/map_server.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "headway/io/atomic_file.hpp"
#include "headway/io/error.hpp"
#include "headway/io/image_io.hpp"
#include "yaml_util.hpp"

namespace headway::io {
namespace fs = std::filesystem;
namespace {

MapMode ParseMode(const internal::YamlMap& map) {
  const std::string mode = map.String("mode", "trinary");
  if (mode == "trinary") return MapMode::kTrinary;
  if (mode == "scale") return MapMode::kScale;
  if (mode == "raw") return MapMode::kRaw;
  map.Fail(map.Get("mode"), "mode must be trinary, scale or raw, not '" + mode + "'");
}

const char* ModeName(MapMode mode) {
  switch (mode) {
    case MapMode::kTrinary:
      return "trinary";
    case MapMode::kScale:
      return "scale";
    case MapMode::kRaw:
      return "raw";
  }
  return "trinary";
}

// Loads the image as 8-bit single channel, averaging colour channels as map_server does.
cv::Mat LoadMapImage(const fs::path& yaml, const MapMetadata& meta) {
  const fs::path image = fs::absolute(yaml).parent_path() / meta.image;
  std::error_code ec;
  if (!fs::is_regular_file(image, ec)) throw DataError(image, "", "map image does not exist");
  cv::Mat raw = ReadImage(image, ImageMode::kUnchanged);
  if (raw.empty()) throw DataError(image, "", "not a readable image (truncated or corrupt)");
  if (raw.depth() != CV_8U) throw DataError(image, "", "map image must have 8-bit pixels");
  cv::Mat gray;
  if (raw.channels() == 1) {
    gray = raw;
  } else {
    std::vector<cv::Mat> channels;
    cv::split(raw, channels);
    const int n = std::min(3, raw.channels());  // alpha is not averaged
    cv::Mat sum = cv::Mat::zeros(raw.size(), CV_32S);
    for (int c = 0; c < n; ++c) {
      cv::Mat c32;
      channels[c].convertTo(c32, CV_32S);
      sum += c32;
    }
    sum.convertTo(gray, CV_8U, 1.0 / n);
  }
  return gray;
}

template <typename T>
core::Grid2D<T> EmptyGridFor(const MapMetadata& meta, const cv::Mat& image, T fill) {
  return core::Grid2D<T>(image.cols, image.rows, meta.resolution, {meta.origin_x, meta.origin_y},
                         fill);
}

void WritePair(const fs::path& yaml, const cv::Mat& image_top_first, double resolution,
               const Eigen::Vector2d& origin, MapMode mode) {
  const fs::path pgm = fs::path(yaml).replace_extension(".pgm");
  const std::vector<std::uint8_t> bytes = EncodePgm(image_top_first);
  YAML::Emitter out;
  out.SetDoublePrecision(10);
  out << YAML::BeginMap;
  out << YAML::Key << "image" << YAML::Value << pgm.filename().string();
  out << YAML::Key << "resolution" << YAML::Value << resolution;
  out << YAML::Key << "origin" << YAML::Value;
  internal::EmitDoubles(out, {origin.x(), origin.y(), 0.0});
  out << YAML::Key << "negate" << YAML::Value << 0;
  out << YAML::Key << "occupied_thresh" << YAML::Value << 0.65;
  out << YAML::Key << "free_thresh" << YAML::Value << 0.196;
  out << YAML::Key << "mode" << YAML::Value << ModeName(mode);
  out << YAML::EndMap;
  const std::string text = std::string(out.c_str()) + "\n";
  WriteBytesAtomically(pgm, bytes);
  WriteAtomically(yaml, [&](std::ostream& o) { o << text; });
}

}  // namespace

MapMetadata ReadMapMetadata(const fs::path& yaml) {
  const YAML::Node root = internal::LoadYamlFile(yaml);
  internal::YamlMap map(yaml, root, "");
  MapMetadata meta;
  meta.image = map.String("image");
  meta.resolution = map.Double("resolution");
  if (meta.resolution <= 0) map.Fail(map.Get("resolution"), "resolution must be positive");
  const auto origin = map.Doubles("origin");
  if (origin.size() != 3) map.Fail(map.Get("origin"), "origin must be [x, y, yaw]");
  meta.origin_x = origin[0];
  meta.origin_y = origin[1];
  meta.origin_yaw = origin[2];
  if (std::abs(meta.origin_yaw) > 1e-9) {
    map.Fail(map.Get("origin"), "rotated maps (origin yaw != 0) are not supported");
  }
  meta.negate = map.Int("negate", 0) != 0;
  meta.occupied_thresh = map.Double("occupied_thresh", meta.occupied_thresh);
  meta.free_thresh = map.Double("free_thresh", meta.free_thresh);
  if (!(meta.free_thresh >= 0 && meta.free_thresh <= meta.occupied_thresh &&
        meta.occupied_thresh <= 1)) {
    map.Fail(root, "need 0 <= free_thresh <= occupied_thresh <= 1");
  }
  meta.mode = ParseMode(map);
  map.RejectUnknownKeys();
  return meta;
}

core::OccupancyGrid ReadOccupancyMap(const fs::path& yaml) {
  const MapMetadata meta = ReadMapMetadata(yaml);
  const cv::Mat image = LoadMapImage(yaml, meta);
  auto grid = EmptyGridFor<std::int8_t>(meta, image, core::kUnknownOccupancy);
  for (int row = 0; row < image.rows; ++row) {
    const int iy = image.rows - 1 - row;  // first image row is the top of the map
    for (int ix = 0; ix < image.cols; ++ix) {
      const int v = image.at<unsigned char>(row, ix);
      std::int8_t value = core::kUnknownOccupancy;
      if (meta.mode == MapMode::kRaw) {
        value = v == 255 ? core::kUnknownOccupancy : static_cast<std::int8_t>(std::min(v, 100));
      } else {
        const double p = meta.negate ? v / 255.0 : (255.0 - v) / 255.0;
        if (p > meta.occupied_thresh) {
          value = 100;
        } else if (p < meta.free_thresh) {
          value = 0;
        } else if (meta.mode == MapMode::kScale) {
          const double ratio = (p - meta.free_thresh) / (meta.occupied_thresh - meta.free_thresh);
          value = static_cast<std::int8_t>(1 + 98 * ratio);
        }
      }
      grid.at(ix, iy) = value;
    }
  }
  return grid;
}

core::CostGrid ReadCostMap(const fs::path& yaml) {
  const MapMetadata meta = ReadMapMetadata(yaml);
  if (meta.mode != MapMode::kRaw) throw DataError(yaml, "", "a cost map must have mode: raw");
  const cv::Mat image = LoadMapImage(yaml, meta);
  auto grid = EmptyGridFor<std::uint8_t>(meta, image, 255);
  for (int row = 0; row < image.rows; ++row) {
    for (int ix = 0; ix < image.cols; ++ix) {
      grid.at(ix, image.rows - 1 - row) = image.at<unsigned char>(row, ix);
    }
  }
  return grid;
}

void WriteOccupancyMap(const fs::path& yaml, const core::OccupancyGrid& grid) {
  cv::Mat image(grid.height(), grid.width(), CV_8UC1);
  for (int iy = 0; iy < grid.height(); ++iy) {
    for (int ix = 0; ix < grid.width(); ++ix) {
      const int v = grid.at(ix, iy);
      unsigned char pixel = 205;
      if (v >= 65) {
        pixel = 0;
      } else if (v >= 0 && v <= 19) {
        pixel = 254;
      }
      image.at<unsigned char>(grid.height() - 1 - iy, ix) = pixel;
    }
  }
  WritePair(yaml, image, grid.resolution(), grid.origin(), MapMode::kTrinary);
}

void WriteCostMap(const fs::path& yaml, const core::CostGrid& grid) {
  cv::Mat image(grid.height(), grid.width(), CV_8UC1);
  for (int iy = 0; iy < grid.height(); ++iy) {
    for (int ix = 0; ix < grid.width(); ++ix) {
      image.at<unsigned char>(grid.height() - 1 - iy, ix) = grid.at(ix, iy);
    }
  }
  WritePair(yaml, image, grid.resolution(), grid.origin(), MapMode::kRaw);
}

}  // namespace headway::io
