// headway_bag_fixture SEQ BAG [--depth-encoding 32FC1|16UC1] [--rgb-encoding rgb8|bgr8|...]
//                             [--compressed] [--frames N]
// Writes a sequence folder into a ROS 1 bag in the TUM bags' layout, with the library `import`
// reads them with: /camera/rgb/image_color (rgb8), /camera/depth/image (32FC1 metres),
// /camera/rgb/camera_info (from camera.yaml or the folder's TUM preset), /tf world -> kinect
// (groundtruth.txt), /tf_static base_link -> the camera and laser frames (camera.yaml's
// mounting), /scan (laser.txt) and /odom (odom.txt). `--compressed` writes the colour files as
// they are (sensor_msgs/CompressedImage, png or jpeg). A test fixture: `--rgb-encoding yuv422`
// writes a bag `import` must refuse.
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "headway/core/camera.hpp"
#include "headway/io/image_io.hpp"
#include "headway/io/laser_io.hpp"
#include "headway/io/sequence.hpp"
#include "headway/io/trajectory_io.hpp"
#include "headway/rosbag1/bag_writer.hpp"

namespace fs = std::filesystem;
using namespace headway;

namespace {

std::vector<std::pair<double, std::string>> ReadList(const fs::path& file) {
  std::vector<std::pair<double, std::string>> out;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    double t = 0;
    std::string path;
    if (s >> t >> path) out.emplace_back(t, path);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: headway_bag_fixture SEQ BAG [--depth-encoding E] [--rgb-encoding E] "
                 "[--compressed] [--frames N]\n";
    return 2;
  }
  const fs::path seq = argv[1], bag_path = argv[2];
  std::string depth_encoding = "32FC1", rgb_encoding = "rgb8";
  bool compressed = false;
  std::size_t frames = 0;
  for (int i = 3; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--depth-encoding" && i + 1 < argc)
      depth_encoding = argv[++i];
    else if (a == "--rgb-encoding" && i + 1 < argc)
      rgb_encoding = argv[++i];
    else if (a == "--compressed")
      compressed = true;
    else if (a == "--frames" && i + 1 < argc)
      frames = std::stoul(argv[++i]);
    else {
      std::cerr << "unknown argument " << a << "\n";
      return 2;
    }
  }
  io::CameraConfig camera;
  const bool has_yaml = fs::exists(seq / "camera.yaml");
  if (has_yaml) {
    camera = io::ReadCameraYaml(seq / "camera.yaml");
  } else if (auto preset = core::TumPresetFromName(seq.string())) {
    camera.intrinsics = *preset;
  } else {
    std::cerr << seq << ": no camera.yaml and no TUM preset in the name\n";
    return 1;
  }
  const core::CameraIntrinsics& k = camera.intrinsics;
  auto rgb = ReadList(seq / "rgb.txt");
  auto depth = ReadList(seq / "depth.txt");
  if (frames > 0) {
    rgb.resize(std::min(frames, rgb.size()));
    depth.resize(std::min(frames, depth.size()));
  }
  const double last = std::max(rgb.back().first, depth.back().first);
  rosbag1::BagWriter bag(bag_path);
  const std::string optical = "openni_rgb_optical_frame";
  if (has_yaml) {
    bag.Write("/tf_static",
              {{rgb.front().first, "base_link", optical, camera.mounting.T_body_camera},
               {rgb.front().first, "base_link", "laser", camera.mounting.T_body_laser}});
  }
  for (const auto& [t, path] : rgb) {
    io::RecordedImage img;
    img.stamp = t;
    if (compressed) {
      std::ifstream in(seq / path, std::ios::binary);
      img.data.assign(std::istreambuf_iterator<char>(in), {});
      img.compressed = true;
      img.format = fs::path(path).extension() == ".png" ? "rgb8; png compressed bgr8"
                                                        : "rgb8; jpeg compressed bgr8";
    } else {
      const cv::Mat bgr = io::ReadImage(seq / path, io::ImageMode::kColor);
      img.width = static_cast<std::uint32_t>(bgr.cols);
      img.height = static_cast<std::uint32_t>(bgr.rows);
      img.encoding = rgb_encoding;
      img.step = img.width * 3;
      img.data.resize(static_cast<std::size_t>(img.step) * img.height);
      const bool swap = rgb_encoding == "rgb8";
      for (int y = 0; y < bgr.rows; ++y)
        for (int x = 0; x < bgr.cols; ++x)
          for (int c = 0; c < 3; ++c)
            img.data[(static_cast<std::size_t>(y) * img.width + x) * 3 + c] =
                bgr.at<cv::Vec3b>(y, x)[swap ? 2 - c : c];
    }
    bag.Write("/camera/rgb/image_color", img, optical);
    io::RecordedCameraInfo info;
    info.stamp = t;
    info.width = static_cast<std::uint32_t>(k.width);
    info.height = static_cast<std::uint32_t>(k.height);
    info.distortion_model = "plumb_bob";
    info.D.assign(k.distortion.begin(), k.distortion.end());
    info.K = {k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1};
    bag.Write("/camera/rgb/camera_info", info, optical);
  }
  for (const auto& [t, path] : depth) {
    const cv::Mat d = io::ReadImage(seq / path, io::ImageMode::kUnchanged);
    io::RecordedImage img;
    img.stamp = t;
    img.width = static_cast<std::uint32_t>(d.cols);
    img.height = static_cast<std::uint32_t>(d.rows);
    img.encoding = depth_encoding;
    const bool mm = depth_encoding == "16UC1";
    img.step = img.width * (mm ? 2 : 4);
    img.data.resize(static_cast<std::size_t>(img.step) * img.height);
    for (int y = 0; y < d.rows; ++y) {
      for (int x = 0; x < d.cols; ++x) {
        const std::uint16_t v = d.at<std::uint16_t>(y, x);
        unsigned char* out = img.data.data() + static_cast<std::size_t>(y) * img.step +
                             static_cast<std::size_t>(x) * (mm ? 2 : 4);
        if (mm) {
          const auto m = static_cast<std::uint16_t>(std::lround(v * 1000.0 / k.depth_scale));
          std::memcpy(out, &m, 2);
        } else {
          const float m = v == 0 ? std::numeric_limits<float>::quiet_NaN()
                                 : static_cast<float>(v / k.depth_scale);
          std::memcpy(out, &m, 4);
        }
      }
    }
    bag.Write("/camera/depth/image", img, "openni_depth_optical_frame");
  }
  if (fs::exists(seq / "groundtruth.txt")) {
    for (const auto& p : io::ReadTumTrajectory(seq / "groundtruth.txt")) {
      if (p.stamp > last + 1.0) break;
      bag.Write("/tf", {{p.stamp, "world", "kinect", p.pose}});
    }
  }
  if (fs::exists(seq / "laser.txt")) {
    for (const auto& s : io::ReadLaserTxt(seq / "laser.txt")) {
      if (s.stamp <= last + 1.0) bag.Write("/scan", s, "laser");
    }
  }
  if (fs::exists(seq / "odom.txt")) {
    for (const auto& p : io::ReadTumTrajectory(seq / "odom.txt")) {
      if (p.stamp <= last + 1.0)
        bag.Write("/odom", io::RecordedOdometry{p.stamp, p.pose}, "odom", "base_link");
    }
  }
  bag.Close();
  std::cout << "bag_fixture: " << rgb.size() << " colour, " << depth.size() << " depth frames into "
            << bag_path.string() << "\n";
  return 0;
}
