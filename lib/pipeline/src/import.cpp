#include "headway/pipeline/import.hpp"

#include <fmt/format.h>
#include <fmt/printf.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <opencv2/core.hpp>

#include "headway/core/camera.hpp"
#include "headway/core/trajectory.hpp"
#include "headway/io/atomic_file.hpp"
#include "headway/io/error.hpp"
#include "headway/io/image_io.hpp"
#include "headway/io/laser_io.hpp"
#include "headway/io/recording.hpp"
#include "headway/io/sequence.hpp"
#include "headway/io/trajectory_io.hpp"
#include "headway/rosbag1/bag_reader.hpp"

namespace headway::pipeline {
namespace fs = std::filesystem;
namespace {

std::string ListTopics(const std::vector<io::TopicInfo>& topics) {
  std::string out;
  for (const auto& t : topics) {
    out += fmt::format("{}{} ({}, {})", out.empty() ? "" : ", ", t.topic, t.type, t.messages);
  }
  return out.empty() ? "none" : out;
}

// Removes a folder unless released: the import's temporary sequence on any error.
struct FolderGuard {
  fs::path dir;
  bool keep = false;
  ~FolderGuard() {
    std::error_code ec;
    if (!keep) fs::remove_all(dir, ec);
  }
};

// 16- or 32-bit values of a row-padded, possibly big-endian buffer.
template <typename T>
T Value(const io::RecordedImage& img, std::uint32_t row, std::uint32_t col) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, img.data.data() + static_cast<std::size_t>(row) * img.step + col * sizeof(T),
              sizeof(T));
  if (img.big_endian) std::reverse(b, b + sizeof(T));
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}

class Importer {
 public:
  Importer(const ImportRequest& r, const fs::path& dir) : r_(r), dir_(dir) {}

  void Image(const std::string& topic, io::RecordedImage&& img) {
    if (topic == r_.rgb) return Color(std::move(img));
    if (topic == r_.depth) return Depth(img);
  }
  void Info(const io::RecordedCameraInfo& info) {
    if (!info_) info_ = info;
  }
  void Scan(const core::LaserScan& s, const std::string& frame) {
    scans_.push_back(s);
    if (scan_frame_.empty()) scan_frame_ = frame;
  }
  void Odometry(const io::RecordedOdometry& o) { odom_.Add(o.stamp, o.T_odom_child); }
  void Transforms(const std::vector<io::RecordedTransform>& list) {
    for (const auto& t : list) {
      if (t.parent == io::FrameId(r_.body_frame)) mounts_[t.child] = t.T_parent_child;
      if (t.parent == parent_ && t.child == child_) gt_.Add(t.stamp, t.T_parent_child);
      if (t.parent == child_ && t.child == parent_) gt_.Add(t.stamp, t.T_parent_child.Inverse());
    }
  }
  void SetGroundTruth(std::string parent, std::string child) {
    parent_ = io::FrameId(std::move(parent));
    child_ = io::FrameId(std::move(child));
  }

  ImportReport Finish(const fs::path& bag) {
    if (rgb_.empty()) throw io::DataError(bag, r_.rgb, "no colour image in the time window");
    if (depth_.empty()) throw io::DataError(bag, r_.depth, "no depth image in the time window");
    if (!info_) throw io::DataError(bag, r_.camera_info, "no CameraInfo in the time window");
    const io::RecordedCameraInfo& ci = *info_;
    io::CameraConfig camera;
    core::CameraIntrinsics& k = camera.intrinsics;
    k.fx = ci.K[0];
    k.fy = ci.K[4];
    k.cx = ci.K[2];
    k.cy = ci.K[5];
    k.width = static_cast<int>(ci.width);
    k.height = static_cast<int>(ci.height);
    k.size_given = true;
    const bool zeros = std::all_of(ci.D.begin(), ci.D.end(), [](double d) { return d == 0.0; });
    if (ci.distortion_model == "plumb_bob" || (zeros && ci.distortion_model.empty())) {
      for (std::size_t i = 0; i < std::min<std::size_t>(5, ci.D.size()); ++i)
        k.distortion[i] = ci.D[i];
    } else if (!zeros) {
      throw io::DataError(bag, r_.camera_info,
                          "distortion model '" + ci.distortion_model +
                              "' is not supported (plumb_bob: k1 k2 p1 p2 k3)");
    }
    k.depth_scale = report_.depth_scale;
    // The sensors' mounting on the body, where the bag's tf has it.
    if (const auto it = mounts_.find(ci.frame); !ci.frame.empty() && it != mounts_.end()) {
      camera.mounting.T_body_camera = it->second;
    }
    if (const auto it = mounts_.find(scan_frame_); !scan_frame_.empty() && it != mounts_.end()) {
      camera.mounting.T_body_laser = it->second;
    }
    std::string why;
    if (!k.IsValid(&why)) throw io::DataError(bag, r_.camera_info, why);
    io::WriteCameraYaml(dir_ / "camera.yaml", camera);
    io::WriteImageList(dir_ / "rgb.txt", rgb_);
    io::WriteImageList(dir_ / "depth.txt", depth_);
    if (!scans_.empty()) io::WriteLaserTxt(dir_ / "laser.txt", scans_);
    if (!odom_.empty()) io::WriteTumTrajectory(dir_ / "odom.txt", odom_);
    if (!parent_.empty()) {
      if (gt_.empty()) {
        throw io::DataError(bag, "/tf", "no transform " + parent_ + " -> " + child_);
      }
      io::WriteTumTrajectory(dir_ / "groundtruth.txt", gt_);
    }
    report_.rgb = rgb_.size();
    report_.depth = depth_.size();
    report_.scans = scans_.size();
    report_.odometry = odom_.size();
    report_.groundtruth = gt_.size();
    return report_;
  }

 private:
  static std::string Name(double stamp, const char* ext) {
    return fmt::sprintf("%.6f.%s", stamp, ext);
  }

  void Unsupported(const std::string& topic, const std::string& encoding, const char* known) {
    throw io::DataError(r_.bag, topic,
                        "image encoding '" + encoding + "' is not supported (" + known + ")");
  }

  void Color(io::RecordedImage&& img) {
    std::string name;
    if (img.compressed) {
      std::string f = img.format;
      std::transform(f.begin(), f.end(), f.begin(), ::tolower);
      const char* ext = f.find("png") != std::string::npos ? "png"
                        : f.find("jpeg") != std::string::npos || f.find("jpg") != std::string::npos
                            ? "jpg"
                            : nullptr;
      if (!ext) Unsupported(r_.rgb, img.format, "compressed png or jpeg");
      name = "rgb/" + Name(img.stamp, ext);
      io::WriteBytesAtomically(dir_ / name, img.data);
      report_.rgb_encoding = img.format;
    } else {
      cv::Mat out;
      const int w = static_cast<int>(img.width), h = static_cast<int>(img.height);
      if (img.step < img.width * (img.encoding == "mono8" ? 1u : 3u) ||
          img.data.size() < static_cast<std::size_t>(img.step) * img.height) {
        throw io::DataError(r_.bag, r_.rgb, "image data shorter than its size");
      }
      if (img.encoding == "rgb8" || img.encoding == "bgr8") {
        const cv::Mat view(h, w, CV_8UC3, img.data.data(), img.step);
        if (img.encoding == "rgb8") {
          out.create(h, w, CV_8UC3);
          for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
              const cv::Vec3b p = view.at<cv::Vec3b>(y, x);
              out.at<cv::Vec3b>(y, x) = cv::Vec3b(p[2], p[1], p[0]);
            }
          }
        } else {
          out = view.clone();
        }
      } else if (img.encoding == "mono8") {
        out = cv::Mat(h, w, CV_8UC1, img.data.data(), img.step).clone();
      } else {
        Unsupported(r_.rgb, img.encoding, "rgb8, bgr8, mono8");
      }
      name = "rgb/" + Name(img.stamp, "png");
      io::WriteBytesAtomically(dir_ / name, io::EncodePng(out, 1, io::PngStrategy::kHuffmanOnly));
      report_.rgb_encoding = img.encoding;
    }
    rgb_.emplace_back(img.stamp, name);
  }

  // The depth scale: the first of 1000 (millimetres) and 5000 (TUM's) at which every reading of
  // the first frame is a whole PNG value (float32 holds those to 0.004 of a unit); else 5000.
  static double ChooseScale(const std::vector<float>& metres) {
    for (double s : {1000.0, 5000.0}) {
      bool whole = true;
      for (float d : metres) {
        if (!(d > 0.0f) || !std::isfinite(d)) continue;
        const double v = d * s;
        if (std::abs(v - std::round(v)) > 0.01) {
          whole = false;
          break;
        }
      }
      if (whole) return s;
    }
    return 5000.0;
  }

  void Depth(const io::RecordedImage& img) {
    if (img.compressed) Unsupported(r_.depth, img.format, "raw 16UC1 or 32FC1 depth");
    const std::uint32_t w = img.width, h = img.height;
    cv::Mat out(static_cast<int>(h), static_cast<int>(w), CV_16UC1);
    const bool mm = img.encoding == "16UC1" || img.encoding == "mono16";
    const bool metres = img.encoding == "32FC1";
    if (!mm && !metres) Unsupported(r_.depth, img.encoding, "16UC1 millimetres, 32FC1 metres");
    if (img.step < w * (mm ? 2u : 4u) || img.data.size() < static_cast<std::size_t>(img.step) * h) {
      throw io::DataError(r_.bag, r_.depth, "image data shorter than its size");
    }
    if (mm) {
      if (report_.depth_scale == 0.0) report_.depth_scale = 1000.0;
      for (std::uint32_t y = 0; y < h; ++y)
        for (std::uint32_t x = 0; x < w; ++x)
          out.at<std::uint16_t>(static_cast<int>(y), static_cast<int>(x)) =
              Value<std::uint16_t>(img, y, x);
    } else {
      std::vector<float> d(static_cast<std::size_t>(w) * h);
      for (std::uint32_t y = 0; y < h; ++y)
        for (std::uint32_t x = 0; x < w; ++x) d[y * w + x] = Value<float>(img, y, x);
      if (report_.depth_scale == 0.0) report_.depth_scale = ChooseScale(d);
      const double s = report_.depth_scale;
      for (std::uint32_t y = 0; y < h; ++y) {
        for (std::uint32_t x = 0; x < w; ++x) {
          const float m = d[y * w + x];
          std::uint16_t v = 0;
          if (std::isfinite(m) && m > 0.0f) {
            const double q = std::round(m * s);
            const double e = std::abs(q - m * s) / s;
            if (e > 0.01 / s) {
              report_.depth_lossless = false;
              report_.depth_max_error = std::max(report_.depth_max_error, e);
            }
            if (q > 65535.0) {
              ++report_.depth_clipped;
            } else {
              v = static_cast<std::uint16_t>(q);
            }
          }
          out.at<std::uint16_t>(static_cast<int>(y), static_cast<int>(x)) = v;
        }
      }
    }
    report_.depth_encoding = img.encoding;
    const std::string name = "depth/" + Name(img.stamp, "png");
    io::WriteBytesAtomically(dir_ / name, io::EncodePng(out, 1, io::PngStrategy::kRle));
    depth_.emplace_back(img.stamp, name);
  }

  const ImportRequest& r_;
  fs::path dir_;
  ImportReport report_;
  std::vector<std::pair<double, std::string>> rgb_, depth_;
  std::optional<io::RecordedCameraInfo> info_;
  std::vector<core::LaserScan> scans_;
  core::Trajectory odom_, gt_;
  std::string parent_, child_;
  std::string scan_frame_;
  std::map<std::string, core::Pose3> mounts_;  // T_body_frame by frame id
};

}  // namespace

bool IsRecording(const fs::path& path) {
  return path.extension() == ".bag" && fs::is_regular_file(path);
}

ImportReport Import(const ImportRequest& request) {
  const auto t0 = std::chrono::steady_clock::now();
  if (request.out.empty()) throw std::invalid_argument("import: give --out SEQ");
  if (!(request.start >= 0.0 && request.duration >= 0.0)) {
    throw std::invalid_argument("import: --start and --duration must be >= 0 s");
  }
  const fs::path out = request.out;
  if (fs::exists(out) && !(fs::is_directory(out) && fs::is_empty(out))) {
    throw io::DataError(out, "", "exists: import writes a new sequence folder");
  }
  const std::unique_ptr<io::RecordingReader> reader = rosbag1::OpenBag(request.bag);
  const std::vector<io::TopicInfo> topics = reader->Topics();
  auto find = [&](const std::string& topic) -> const io::TopicInfo* {
    for (const auto& t : topics)
      if (t.topic == topic) return &t;
    return nullptr;
  };
  auto require = [&](const std::string& topic, const char* what) {
    if (!find(topic)) {
      throw io::DataError(
          request.bag, "",
          fmt::format("no {} topic {}; the bag has: {}", what, topic, ListTopics(topics)));
    }
  };
  require(request.rgb, "colour");
  require(request.depth, "depth");
  require(request.camera_info, "camera_info");
  ImportRequest r = request;
  auto optional_topic = [&](std::string& topic, const char* fallback, const char* type,
                            const char* what) {
    if (!topic.empty()) return require(topic, what);
    const io::TopicInfo* t = find(fallback);
    if (t && t->type == type) topic = fallback;
  };
  optional_topic(r.scan, "/scan", "sensor_msgs/LaserScan", "laser");
  optional_topic(r.odom, "/odom", "nav_msgs/Odometry", "odometry");
  std::vector<std::string> read{r.rgb, r.depth, r.camera_info};
  if (!r.scan.empty()) read.push_back(r.scan);
  if (!r.odom.empty()) read.push_back(r.odom);

  const fs::path parent = fs::absolute(out).parent_path();
  fs::create_directories(parent);
  // A killed import (a signal cannot remove a folder safely) leaves `.NAME.import.PID`: removed
  // here once its process is gone.
  io::RemoveStaleFolders(parent, "." + out.filename().string() + ".import.");
  FolderGuard guard{parent / fmt::format(".{}.import.{}", out.filename().string(), getpid())};
  fs::remove_all(guard.dir);
  fs::create_directories(guard.dir / "rgb");
  fs::create_directories(guard.dir / "depth");
  Importer importer(r, guard.dir);
  if (!r.groundtruth.empty()) {
    const auto colon = r.groundtruth.find(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == r.groundtruth.size()) {
      throw std::invalid_argument("import: --groundtruth is PARENT:CHILD (TUM: /world:/kinect)");
    }
    importer.SetGroundTruth(r.groundtruth.substr(0, colon), r.groundtruth.substr(colon + 1));
  }
  for (const char* tf : {"/tf", "/tf_static"})
    if (find(tf)) read.push_back(tf);
  io::RecordingVisitor v;
  v.image = [&](const std::string& topic, io::RecordedImage&& img) {
    importer.Image(topic, std::move(img));
  };
  v.camera_info = [&](const std::string& topic, const io::RecordedCameraInfo& info) {
    if (topic == r.camera_info) importer.Info(info);
  };
  v.scan = [&](const std::string& topic, const core::LaserScan& s, const std::string& frame) {
    if (topic == r.scan) importer.Scan(s, frame);
  };
  v.odometry = [&](const std::string& topic, const io::RecordedOdometry& o) {
    if (topic == r.odom) importer.Odometry(o);
  };
  v.transforms = [&](const std::string&, const std::vector<io::RecordedTransform>& list) {
    importer.Transforms(list);
  };
  const double start = reader->StartTime() + r.start;
  const double end = r.duration > 0.0 ? start + r.duration : reader->EndTime();
  reader->Read(read, start, end, v);
  ImportReport report = importer.Finish(request.bag);
  if (fs::exists(out)) fs::remove(out);  // an empty folder
  fs::rename(guard.dir, out);
  guard.keep = true;
  report.megabytes = static_cast<double>(fs::file_size(request.bag)) / 1e6;
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

}  // namespace headway::pipeline
