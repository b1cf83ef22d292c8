// libheadway_rosbag.so, its reading side: io::RecordingReader over Debian's librosbag-storage.
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>

#include <cmath>
#include <map>

#include "headway/io/error.hpp"
#include "plugin_api.hpp"
#include "ros_time.hpp"

namespace headway::rosbag1 {

std::unique_ptr<io::RecordingReader> OpenRosBag(const std::filesystem::path& bag);

namespace {

using internal::Seconds;
using internal::ToTime;

core::Pose3 ToPose(const geometry_msgs::Vector3& t, const geometry_msgs::Quaternion& q) {
  return core::Pose3(Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized(),
                     Eigen::Vector3d(t.x, t.y, t.z));
}

class BagReader : public io::RecordingReader {
 public:
  explicit BagReader(std::filesystem::path path) : path_(std::move(path)) {
    if (!std::filesystem::is_regular_file(path_)) throw io::DataError(path_, "", "missing");
    try {
      bag_.open(path_.string(), rosbag::bagmode::Read);
      rosbag::View all(bag_);
      start_ = Seconds(all.getBeginTime());
      end_ = Seconds(all.getEndTime());
      std::map<std::string, TopicCount> topics;
      for (const rosbag::ConnectionInfo* c : all.getConnections()) {
        topics[c->topic].type = c->datatype;
      }
      for (auto& [topic, info] : topics) {
        info.messages = rosbag::View(bag_, rosbag::TopicQuery(topic)).size();
        topics_.push_back({topic, info.type, info.messages});
      }
    } catch (const io::DataError&) {
      throw;
    } catch (const std::exception& e) {
      throw io::DataError(
          path_, "",
          std::string("cannot read it as a ROS 1 bag (truncated or not a bag): ") + e.what());
    }
  }

  const std::filesystem::path& path() const override { return path_; }
  std::vector<io::TopicInfo> Topics() const override { return topics_; }
  double StartTime() const override { return start_; }
  double EndTime() const override { return end_; }

  void Read(const std::vector<std::string>& topics, double start, double end,
            const io::RecordingVisitor& v) override {
    try {
      rosbag::View view(bag_, rosbag::TopicQuery(topics), ToTime(start), ToTime(end));
      for (const rosbag::MessageInstance& m : view) Dispatch(m, v);
    } catch (const io::DataError&) {
      throw;
    } catch (const std::exception& e) {
      throw io::DataError(path_, "",
                          std::string("unreadable message (truncated bag?): ") + e.what());
    }
  }

 private:
  struct TopicCount {
    std::string type;
    std::size_t messages = 0;
  };

  void Dispatch(const rosbag::MessageInstance& m, const io::RecordingVisitor& v) const {
    const std::string& type = m.getDataType();
    const std::string& topic = m.getTopic();
    if (type == "sensor_msgs/Image" && v.image) {
      const auto msg = m.instantiate<sensor_msgs::Image>();
      io::RecordedImage img;
      img.stamp = Seconds(msg->header.stamp);
      img.width = msg->width;
      img.height = msg->height;
      img.step = msg->step;
      img.encoding = msg->encoding;
      img.big_endian = msg->is_bigendian != 0;
      img.data = msg->data;
      v.image(topic, std::move(img));
    } else if (type == "sensor_msgs/CompressedImage" && v.image) {
      const auto msg = m.instantiate<sensor_msgs::CompressedImage>();
      io::RecordedImage img;
      img.stamp = Seconds(msg->header.stamp);
      img.compressed = true;
      img.format = msg->format;
      img.data = msg->data;
      v.image(topic, std::move(img));
    } else if (type == "sensor_msgs/CameraInfo" && v.camera_info) {
      const auto msg = m.instantiate<sensor_msgs::CameraInfo>();
      io::RecordedCameraInfo info;
      info.stamp = Seconds(msg->header.stamp);
      info.frame = io::FrameId(msg->header.frame_id);
      info.width = msg->width;
      info.height = msg->height;
      info.distortion_model = msg->distortion_model;
      info.D = msg->D;
      for (int i = 0; i < 9; ++i)
        info.K[static_cast<std::size_t>(i)] = msg->K[static_cast<std::size_t>(i)];
      v.camera_info(topic, info);
    } else if (type == "sensor_msgs/LaserScan" && v.scan) {
      const auto msg = m.instantiate<sensor_msgs::LaserScan>();
      core::LaserScan s;
      s.stamp = Seconds(msg->header.stamp);
      s.angle_min = msg->angle_min;
      s.angle_increment = msg->angle_increment;
      s.range_min = msg->range_min;
      s.range_max = msg->range_max;
      s.ranges = msg->ranges;
      // ROS marks no return by inf, NaN or a reading beyond range_max; Headway by range_max.
      for (float& r : s.ranges) {
        if (!std::isfinite(r) || r > msg->range_max) r = msg->range_max;
      }
      v.scan(topic, s, io::FrameId(msg->header.frame_id));
    } else if (type == "nav_msgs/Odometry" && v.odometry) {
      const auto msg = m.instantiate<nav_msgs::Odometry>();
      io::RecordedOdometry o;
      o.stamp = Seconds(msg->header.stamp);
      const auto& p = msg->pose.pose;
      geometry_msgs::Vector3 t;
      t.x = p.position.x, t.y = p.position.y, t.z = p.position.z;
      o.T_odom_child = ToPose(t, p.orientation);
      v.odometry(topic, o);
    } else if (type == "tf2_msgs/TFMessage" && v.transforms) {
      const auto msg = m.instantiate<tf2_msgs::TFMessage>();
      std::vector<io::RecordedTransform> out;
      for (const auto& t : msg->transforms) {
        out.push_back({Seconds(t.header.stamp), io::FrameId(t.header.frame_id),
                       io::FrameId(t.child_frame_id),
                       ToPose(t.transform.translation, t.transform.rotation)});
      }
      v.transforms(topic, out);
    }
  }

  std::filesystem::path path_;
  mutable rosbag::Bag bag_;
  double start_ = 0.0, end_ = 0.0;
  std::vector<io::TopicInfo> topics_;
};

}  // namespace

std::unique_ptr<io::RecordingReader> OpenRosBag(const std::filesystem::path& bag) {
  return std::make_unique<BagReader>(bag);
}

}  // namespace headway::rosbag1
