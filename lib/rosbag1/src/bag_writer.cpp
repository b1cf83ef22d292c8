#include "headway/rosbag1/bag_writer.hpp"

#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>

#include <cmath>
#include <stdexcept>

#include "ros_time.hpp"

namespace headway::rosbag1 {
namespace {

using internal::ToTime;

std_msgs::Header Header(double stamp, const std::string& frame) {
  std_msgs::Header h;
  h.stamp = ToTime(stamp);
  h.frame_id = frame;
  return h;
}

}  // namespace

struct BagWriter::Impl {
  rosbag::Bag bag;
};

BagWriter::BagWriter(const std::filesystem::path& bag) : impl_(std::make_unique<Impl>()) {
  try {
    impl_->bag.open(bag.string(), rosbag::bagmode::Write);
  } catch (const std::exception& e) {
    throw std::runtime_error(bag.string() + ": cannot create the bag: " + e.what());
  }
}

BagWriter::~BagWriter() = default;

void BagWriter::Close() { impl_->bag.close(); }

void BagWriter::Write(const std::string& topic, const io::RecordedImage& image,
                      const std::string& frame) {
  if (image.compressed) {
    sensor_msgs::CompressedImage m;
    m.header = Header(image.stamp, frame);
    m.format = image.format;
    m.data = image.data;
    impl_->bag.write(topic, m.header.stamp, m);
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
  impl_->bag.write(topic, m.header.stamp, m);
}

void BagWriter::Write(const std::string& topic, const io::RecordedCameraInfo& info,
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
  impl_->bag.write(topic, m.header.stamp, m);
}

void BagWriter::Write(const std::string& topic, const core::LaserScan& scan,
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
  impl_->bag.write(topic, m.header.stamp, m);
}

void BagWriter::Write(const std::string& topic, const io::RecordedOdometry& o,
                      const std::string& frame, const std::string& child) {
  nav_msgs::Odometry m;
  m.header = Header(o.stamp, frame);
  m.child_frame_id = child;
  const Eigen::Vector3d& t = o.T_odom_child.translation();
  const Eigen::Quaterniond& q = o.T_odom_child.rotation();
  m.pose.pose.position.x = t.x(), m.pose.pose.position.y = t.y(), m.pose.pose.position.z = t.z();
  m.pose.pose.orientation.x = q.x(), m.pose.pose.orientation.y = q.y();
  m.pose.pose.orientation.z = q.z(), m.pose.pose.orientation.w = q.w();
  impl_->bag.write(topic, m.header.stamp, m);
}

void BagWriter::Write(const std::string& topic,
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
  impl_->bag.write(topic, m.transforms.front().header.stamp, m);
}

}  // namespace headway::rosbag1
