#pragma once
// The table libheadway_rosbag.so exports (plugin/) and bag_loader.cpp calls. Both sides are built
// from this header in the same build with the same compiler and standard library, so C++ types
// cross the boundary, and so do exceptions: io::DataError thrown in the module is caught by its
// type's name in the caller (the module holds its own build of core's error.cpp).

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "headway/io/recording.hpp"

namespace headway::rosbag1 {

inline constexpr int kBagPluginAbi = 1;

// A ROS 1 bag being written (BagWriter's calls, which it forwards).
class BagSink {
 public:
  virtual ~BagSink() = default;
  virtual void Write(const std::string& topic, const io::RecordedImage& image,
                     const std::string& frame) = 0;
  virtual void Write(const std::string& topic, const io::RecordedCameraInfo& info,
                     const std::string& frame) = 0;
  virtual void Write(const std::string& topic, const core::LaserScan& scan,
                     const std::string& frame) = 0;
  virtual void Write(const std::string& topic, const io::RecordedOdometry& odometry,
                     const std::string& frame, const std::string& child) = 0;
  virtual void Write(const std::string& topic,
                     const std::vector<io::RecordedTransform>& transforms) = 0;
  virtual void Close() = 0;
};

struct BagPluginApi {
  int abi;
  // As OpenBag (bag_reader.hpp).
  std::unique_ptr<io::RecordingReader> (*open_bag)(const std::filesystem::path& bag);
  // A new bag; throws std::runtime_error when it cannot be created.
  std::unique_ptr<BagSink> (*create_bag)(const std::filesystem::path& bag);
};

}  // namespace headway::rosbag1

// The module's one exported symbol.
extern "C" const headway::rosbag1::BagPluginApi* headway_rosbag_plugin_api();
inline constexpr const char* kBagPluginEntryPoint = "headway_rosbag_plugin_api";
