#pragma once
// A sequence folder in the TUM RGB-D layout (docs/formats.md, "Input: a sequence folder").

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "headway/core/camera.hpp"
#include "headway/core/frames.hpp"
#include "headway/core/trajectory.hpp"

namespace headway::io {

struct StampedFile {
  double stamp = 0.0;          // seconds
  std::filesystem::path path;  // absolute
};

struct RgbdFrame {
  double rgb_stamp = 0.0;
  std::filesystem::path rgb;
  double depth_stamp = 0.0;
  std::filesystem::path depth;
};

using core::CameraConfig;

struct Sequence {
  std::filesystem::path root;     // absolute
  std::vector<RgbdFrame> frames;  // associated colour/depth pairs in time order
  CameraConfig camera;
  std::string camera_source;  // "camera.yaml" or "TUM preset freiburgN"
  // Depth known to be registered to colour, one pinhole for both: the TUM preset (the benchmark
  // ships depth images registered to the colour camera by the OpenNI driver). With camera.yaml
  // and one pinhole it is not known (raw Kinect frames, 7-Scenes): extract estimates it.
  bool depth_registered = false;
  std::optional<core::Trajectory> groundtruth;  // T_world_camera, when groundtruth.txt exists
  std::optional<std::filesystem::path> laser;   // laser.txt, when it exists
};

// Reads `rgb.txt`/`depth.txt` (`timestamp path`, paths relative to the folder) and checks that
// every listed image exists.
std::vector<StampedFile> ReadImageList(const std::filesystem::path& file);

struct SequenceOptions {
  double max_association_difference = 0.02;  // seconds, as TUM's associate.py
};

// Reads a whole sequence folder. The camera comes from camera.yaml, else from the TUM preset
// named by the folder; neither is a DataError. Throws DataError on any malformed file.
Sequence ReadSequence(const std::filesystem::path& folder, const SequenceOptions& options = {});

// Writes an rgb.txt/depth.txt list: `timestamp path` a line, stamps with 6 decimals; paths as
// given (relative to the list's folder).
void WriteImageList(const std::filesystem::path& file,
                    const std::vector<std::pair<double, std::string>>& entries);

// camera.yaml: fx fy cx cy depth_scale width height distortion T_body_camera T_body_laser.
// Unknown keys are an error naming the key and line.
CameraConfig ReadCameraYaml(const std::filesystem::path& file);
void WriteCameraYaml(const std::filesystem::path& file, const CameraConfig& camera);

}  // namespace headway::io
