#pragma once
// `headway import`: a recording (a ROS 1 bag) into the sequence folder the stages read
// (docs/formats.md): rgb/, depth/ (16-bit PNG), rgb.txt, depth.txt, camera.yaml from CameraInfo,
// laser.txt from LaserScan, odom.txt from Odometry, groundtruth.txt from a tf transform.
// The folder appears complete or not at all (written beside it under a temporary name, removed on
// any error; one a killed import left is removed by the next import into the same folder).

#include <filesystem>
#include <string>

namespace headway::pipeline {

struct ImportRequest {
  std::filesystem::path bag, out;
  // TUM's topics by default.
  std::string rgb = "/camera/rgb/image_color";
  std::string depth = "/camera/depth/image";
  std::string camera_info = "/camera/rgb/camera_info";
  std::string scan, odom;   // empty: /scan and /odom when the bag has them, else none
  std::string groundtruth;  // "PARENT:CHILD" of a tf transform (TUM: /world:/kinect); empty: none
  // The body frame (X right, Y forward, Z up at the machine): where /tf_static has it to the
  // camera's optical frame (CameraInfo's frame id) and the scan's frame, camera.yaml gets
  // T_body_camera and T_body_laser from them; else the defaults (docs/formats.md).
  std::string body_frame = "base_link";
  double start = 0.0;     // seconds from the bag's first message
  double duration = 0.0;  // seconds; 0: to the end
};

struct ImportReport {
  std::size_t rgb = 0, depth = 0, scans = 0, odometry = 0, groundtruth = 0;
  std::string rgb_encoding, depth_encoding;
  double depth_scale = 0.0;       // camera.yaml's: PNG value per metre
  bool depth_lossless = true;     // every depth reading is an integer PNG value at that scale
  double depth_max_error = 0.0;   // metres, the largest rounding where not lossless
  std::size_t depth_clipped = 0;  // readings beyond the 16-bit range, written as 0 (none)
  double megabytes = 0.0;         // of the bag
  double seconds = 0.0;
};

ImportReport Import(const ImportRequest& request);

// True for a path `run` and `import` read as a recording (a ROS 1 bag: `*.bag`).
bool IsRecording(const std::filesystem::path& path);

}  // namespace headway::pipeline
