#pragma once
// Recordings as users have them (ROS 1 bags today; ROS 2 sqlite3/MCAP later): the messages
// Headway imports, in neutral types, behind one reader interface. `pipeline::Import` turns them
// into a sequence folder; no stage sees a recording.
//
// Units and frames are the messages' own: stamps in seconds (the header stamp), images as their
// bytes, ranges in metres in the laser frame, poses T_parent_child.

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "headway/core/pose.hpp"
#include "headway/core/scan.hpp"

namespace headway::io {

// A frame id as the recordings compare them: without ROS 1's leading '/' ("/world" = "world").
inline std::string FrameId(std::string id) {
  if (!id.empty() && id[0] == '/') id.erase(0, 1);
  return id;
}

struct RecordedImage {
  double stamp = 0.0;
  // Raw (sensor_msgs/Image): width, height, encoding (rgb8, bgr8, mono8, 16UC1, 32FC1, ...),
  // bytes per row, byte order; compressed (sensor_msgs/CompressedImage): `format` ("png",
  // "jpeg", or ROS's "rgb8; jpeg compressed bgr8" forms) and the file's bytes.
  std::uint32_t width = 0, height = 0, step = 0;
  std::string encoding;
  bool big_endian = false;
  bool compressed = false;
  std::string format;
  std::vector<std::uint8_t> data;
};

struct RecordedCameraInfo {
  double stamp = 0.0;
  std::string frame;  // the camera's optical frame id, without a leading '/'
  std::uint32_t width = 0, height = 0;
  std::string distortion_model;  // plumb_bob, rational_polynomial, equidistant, or empty
  std::vector<double> D;         // the model's coefficients
  std::array<double, 9> K{};     // row-major intrinsic matrix, pixels
};

struct RecordedTransform {
  double stamp = 0.0;
  std::string parent, child;  // frame ids, without a leading '/'
  core::Pose3 T_parent_child;
};

struct RecordedOdometry {
  double stamp = 0.0;
  core::Pose3 T_odom_child;  // pose.pose
};

struct TopicInfo {
  std::string topic, type;  // e.g. /camera/rgb/image_color, sensor_msgs/Image
  std::size_t messages = 0;
};

// Receives the messages of the topics asked for, in time order; `topic` names the one each came
// from. A callback left empty skips its kind.
struct RecordingVisitor {
  std::function<void(const std::string& topic, RecordedImage&&)> image;
  std::function<void(const std::string& topic, const RecordedCameraInfo&)> camera_info;
  // `frame`: the scan's frame id, without a leading '/'.
  std::function<void(const std::string& topic, const core::LaserScan&, const std::string& frame)>
      scan;
  std::function<void(const std::string& topic, const RecordedOdometry&)> odometry;
  std::function<void(const std::string& topic, const std::vector<RecordedTransform>&)> transforms;
};

class RecordingReader {
 public:
  virtual ~RecordingReader() = default;
  virtual const std::filesystem::path& path() const = 0;
  virtual std::vector<TopicInfo> Topics() const = 0;
  virtual double StartTime() const = 0;  // seconds, of the first message
  virtual double EndTime() const = 0;
  // Messages of `topics` with stamps of receipt in [start, end] (seconds, absolute), in time
  // order. Throws DataError naming the recording when it cannot be read (truncated, corrupt).
  virtual void Read(const std::vector<std::string>& topics, double start, double end,
                    const RecordingVisitor& visitor) = 0;
};

}  // namespace headway::io
