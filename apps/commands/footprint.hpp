#pragma once
// Shared by costmap and plan: the --footprint option's text, "x1,y1;x2,y2;..." (metres, body
// frame), and map-frame poses "x,y,yaw".

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <sstream>
#include <string>
#include <vector>

namespace headway::apps {

inline std::vector<double> ParseNumbers(const std::string& option, const std::string& text,
                                        std::size_t count) {
  std::vector<double> out;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ',')) {
    try {
      std::size_t used = 0;
      out.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw CLI::ValidationError(option, "not a number: '" + item + "' in '" + text + "'");
    }
  }
  if (out.size() != count) {
    throw CLI::ValidationError(option, "expected " + std::to_string(count) +
                                           " comma-separated numbers, got '" + text + "'");
  }
  return out;
}

inline std::vector<Eigen::Vector2d> ParseFootprint(const std::string& text) {
  std::vector<Eigen::Vector2d> out;
  std::stringstream all(text);
  std::string vertex;
  while (std::getline(all, vertex, ';')) {
    const auto v = ParseNumbers("--footprint", vertex, 2);
    out.emplace_back(v[0], v[1]);
  }
  if (out.size() < 3) throw CLI::ValidationError("--footprint", "needs at least 3 vertices");
  return out;
}

inline Eigen::Vector3d ParsePose(const std::string& option, const std::string& text) {
  const auto v = ParseNumbers(option, text, 3);
  return {v[0], v[1], v[2]};
}

}  // namespace headway::apps
