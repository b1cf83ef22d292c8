// libheadway_rosbag.so, its writing side (BagSink over rosbag::Bag) and the exported table.
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>

#include <cmath>
#include <stdexcept>

#include "plugin_api.hpp"
#include "ros_time.hpp"

namespace headway::rosbag1 {

std::unique_ptr<io::RecordingReader> OpenRosBag(const std::filesystem::path& bag);

namespace {

using internal::ToTime;

std_msgs::Header Header(double stamp, const std::string& frame) {
  std_msgs::Header h;
  h.stamp = ToTime(stamp);
  h.frame_id = frame;
  return h;
}

class RosBagSink : public BagSink {
 public:
  explicit RosBagSink(const std::filesystem::path& bag) {
    try {
      bag_.open(bag.string(), rosbag::bagmode::Write);
    } catch (const std::exception& e) {
      throw std::runtime_error(bag.string() + ": cannot create the bag: " + e.what());
    }
  }
  void Write(const std::string& topic, const io::RecordedImage& image,
             const std::string& frame) override;
  void Write(const std::string& topic, const io::RecordedCameraInfo& info,
             const std::string& frame) override;
  void Write(const std::string& topic, const core::LaserScan& scan,
             const std::string& frame) override;
  void Write(const std::string& topic, const io::RecordedOdometry& odometry,
             const std::string& frame, const std::string& child) override;
  void Write(const std::string& topic,
             const std::vector<io::RecordedTransform>& transforms) override;
  void Close() override { bag_.close(); }

 private:
  rosbag::Bag bag_;
};

void RosBagSink::Write(const std::string& topic, const io::RecordedImage& image,
                       const std::string& frame) {
  if (image.compressed) {
    sensor_msgs::CompressedImage m;
    m.header = Header(image.stamp, frame);
    m.format = image.format;
    m.data = image.data;
    bag_.write(topic, m.header.stamp, m);
    return;
  }
  sensor_msgs::Image m;
  m.header = Header(image.stamp, frame);
  m.width = image.width;
  m.height = image.height;
  m.step = image.step;
  m.encoding = image.encoding;
  m.is_bigendian = image.big_endian;
  m.data = image.data;
  bag_.write(topic, m.header.stamp, m);
}

void RosBagSink::Write(const std::string& topic, const io::RecordedCameraInfo& info,
                       const std::string& frame) {
  sensor_msgs::CameraInfo m;
  m.header = Header(info.stamp, frame);
  m.width = info.width;
  m.height = info.height;
  m.distortion_model = info.distortion_model;
  m.D = info.D;
  for (std::size_t i = 0; i < 9; ++i) m.K[i] = info.K[i];
  // P = [K | 0] and R = I, as for a monocular camera.
  m.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  m.P = {info.K[0], info.K[1], info.K[2], 0, info.K[3], info.K[4], info.K[5], 0, 0, 0, 1, 0};
  bag_.write(topic, m.header.stamp, m);
}

void RosBagSink::Write(const std::string& topic, const core::LaserScan& scan,
                       const std::string& frame) {
  sensor_msgs::LaserScan m;
  m.header = Header(scan.stamp, frame);
  m.angle_min = static_cast<float>(scan.angle_min);
  m.angle_increment = static_cast<float>(scan.angle_increment);
  m.angle_max = static_cast<float>(
      scan.angle_min + scan.angle_increment * (static_cast<double>(scan.ranges.size()) - 1));
  m.range_min = static_cast<float>(scan.range_min);
  m.range_max = static_cast<float>(scan.range_max);
  m.ranges = scan.ranges;
  bag_.write(topic, m.header.stamp, m);
}

void RosBagSink::Write(const std::string& topic, const io::RecordedOdometry& o,
                       const std::string& frame, const std::string& child) {
  nav_msgs::Odometry m;
  m.header = Header(o.stamp, frame);
  m.child_frame_id = child;
  const Eigen::Vector3d& t = o.T_odom_child.translation();
  const Eigen::Quaterniond& q = o.T_odom_child.rotation();
  m.pose.pose.position.x = t.x(), m.pose.pose.position.y = t.y(), m.pose.pose.position.z = t.z();
  m.pose.pose.orientation.x = q.x(), m.pose.pose.orientation.y = q.y();
  m.pose.pose.orientation.z = q.z(), m.pose.pose.orientation.w = q.w();
  bag_.write(topic, m.header.stamp, m);
}

void RosBagSink::Write(const std::string& topic,
                       const std::vector<io::RecordedTransform>& transforms) {
  if (transforms.empty()) return;
  tf2_msgs::TFMessage m;
  for (const auto& tr : transforms) {
    geometry_msgs::TransformStamped t;
    t.header = Header(tr.stamp, "/" + tr.parent);
    t.child_frame_id = "/" + tr.child;
    const Eigen::Vector3d& p = tr.T_parent_child.translation();
    const Eigen::Quaterniond& q = tr.T_parent_child.rotation();
    t.transform.translation.x = p.x(), t.transform.translation.y = p.y();
    t.transform.translation.z = p.z();
    t.transform.rotation.x = q.x(), t.transform.rotation.y = q.y();
    t.transform.rotation.z = q.z(), t.transform.rotation.w = q.w();
    m.transforms.push_back(t);
  }
  bag_.write(topic, m.transforms.front().header.stamp, m);
}

std::unique_ptr<BagSink> CreateRosBag(const std::filesystem::path& bag) {
  return std::make_unique<RosBagSink>(bag);
}

constexpr BagPluginApi kApi{kBagPluginAbi, OpenRosBag, CreateRosBag};

}  // namespace
}  // namespace headway::rosbag1

extern "C" __attribute__((visibility("default"))) const headway::rosbag1::BagPluginApi*
headway_rosbag_plugin_api() {
  return &headway::rosbag1::kApi;
}
