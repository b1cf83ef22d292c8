#pragma once
// Writes the neutral recording messages into a ROS 1 bag with the same library that reads them:
// the test fixtures (a sequence folder written out in the TUM bags' layout) and, later, export.
// Each message is stamped with its own stamp (header and time of receipt).

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "headway/io/recording.hpp"

namespace headway::rosbag1 {

class BagWriter {
 public:
  // Throws std::runtime_error when the bag cannot be created.
  explicit BagWriter(const std::filesystem::path& bag);
  ~BagWriter();
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  // `frame`: the header's frame id.
  void Write(const std::string& topic, const io::RecordedImage& image, const std::string& frame);
  void Write(const std::string& topic, const io::RecordedCameraInfo& info,
             const std::string& frame);
  void Write(const std::string& topic, const core::LaserScan& scan, const std::string& frame);
  void Write(const std::string& topic, const io::RecordedOdometry& odometry,
             const std::string& frame, const std::string& child);
  void Write(const std::string& topic, const std::vector<io::RecordedTransform>& transforms);
  void Close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace headway::rosbag1
