#pragma once
// io::RecordingReader for ROS 1 bags, with Debian's librosbag-storage and the message packages
// (no ROS installation, no roscore). Message types: sensor_msgs/Image, CompressedImage,
// CameraInfo, LaserScan; nav_msgs/Odometry; tf2_msgs/TFMessage (on /tf and /tf_static).

#include <filesystem>
#include <memory>

#include "headway/io/recording.hpp"

namespace headway::rosbag1 {

// Throws io::DataError naming the bag when it cannot be opened (missing, truncated, not a bag).
std::unique_ptr<io::RecordingReader> OpenBag(const std::filesystem::path& bag);

}  // namespace headway::rosbag1
