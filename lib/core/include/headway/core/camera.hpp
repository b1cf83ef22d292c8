#pragma once
// Pinhole camera intrinsics with Brown-Conrady distortion, the depth scale, and the TUM presets.

#include <array>
#include <optional>
#include <string>

namespace headway::core {

// A pinhole's focal lengths and principal point, pixels.
struct Pinhole {
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
};

struct CameraIntrinsics {
  double fx = 0.0, fy = 0.0;  // pixels
  double cx = 0.0, cy = 0.0;  // pixels
  int width = 640, height = 480;
  // True when the sequence's camera.yaml states width and height: its images must then have
  // that size (without them 640 x 480 is assumed, and not checked against the images).
  bool size_given = false;
  std::array<double, 5> distortion{0, 0, 0, 0, 0};  // k1, k2, p1, p2, k3 (OpenCV order)
  double depth_scale = 5000.0;                      // depth image value per metre
  // The colour camera's own pinhole when depth is not registered to colour (raw Kinect frames,
  // 7-Scenes): fx..cy above then describe the depth image, a colour pixel's ray is looked up in
  // the depth image through this pinhole, and a depth point's colour is read where this pinhole
  // sees it (the cameras' few-centimetre baseline is ignored).
  // Unset: depth registered to colour, one pinhole for both.
  std::optional<Pinhole> color;

  bool IsValid(std::string* why) const;
  bool HasDistortion() const;
};

enum class TumCamera { kFreiburg1, kFreiburg2, kFreiburg3 };

// The TUM RGB-D benchmark's published colour intrinsics and distortion (depth scale 5000).
CameraIntrinsics TumPreset(TumCamera camera);
// The preset named in a path ("freiburg1", "freiburg2", "freiburg3", also "fr1".."fr3").
std::optional<CameraIntrinsics> TumPresetFromName(const std::string& path);

}  // namespace headway::core
