#include "headway/core/camera.hpp"

#include <cmath>
#include <regex>

namespace headway::core {

bool CameraIntrinsics::IsValid(std::string* why) const {
  auto fail = [&](const char* msg) {
    if (why) *why = msg;
    return false;
  };
  if (!(fx > 0 && fy > 0 && std::isfinite(fx) && std::isfinite(fy))) {
    return fail("fx and fy must be positive");
  }
  if (!std::isfinite(cx) || !std::isfinite(cy)) return fail("cx and cy must be finite");
  if (width <= 0 || height <= 0) return fail("width and height must be positive");
  if (!(depth_scale > 0 && std::isfinite(depth_scale))) return fail("depth_scale must be positive");
  for (double d : distortion) {
    if (!std::isfinite(d)) return fail("distortion coefficients must be finite");
  }
  if (color &&
      !(color->fx > 0 && color->fy > 0 && std::isfinite(color->fx) && std::isfinite(color->fy) &&
        std::isfinite(color->cx) && std::isfinite(color->cy))) {
    return fail("color_fx and color_fy must be positive, color_cx and color_cy finite");
  }
  return true;
}

bool CameraIntrinsics::HasDistortion() const {
  for (double d : distortion) {
    if (d != 0.0) return true;
  }
  return false;
}

CameraIntrinsics TumPreset(TumCamera camera) {
  CameraIntrinsics k;
  k.depth_scale = 5000.0;
  switch (camera) {
    case TumCamera::kFreiburg1:
      k.fx = 517.3, k.fy = 516.5, k.cx = 318.6, k.cy = 255.3;
      k.distortion = {0.2624, -0.9531, -0.0054, 0.0026, 1.1633};
      break;
    case TumCamera::kFreiburg2:
      k.fx = 520.9, k.fy = 521.0, k.cx = 325.1, k.cy = 249.7;
      k.distortion = {0.2312, -0.7849, -0.0033, -0.0001, 0.9172};
      break;
    case TumCamera::kFreiburg3:
      k.fx = 535.4, k.fy = 539.2, k.cx = 320.1, k.cy = 247.6;
      break;
  }
  return k;
}

std::optional<CameraIntrinsics> TumPresetFromName(const std::string& path) {
  static const std::regex kPattern(R"((freiburg|fr)([123])(?![0-9]))", std::regex::icase);
  std::smatch m;
  // The last match wins: the sequence folder comes after any parent folders.
  std::optional<CameraIntrinsics> found;
  for (auto it = std::sregex_iterator(path.begin(), path.end(), kPattern);
       it != std::sregex_iterator(); ++it) {
    const int n = (*it)[2].str()[0] - '0';
    found = TumPreset(n == 1 ? TumCamera::kFreiburg1
                             : (n == 2 ? TumCamera::kFreiburg2 : TumCamera::kFreiburg3));
  }
  return found;
}

}  // namespace headway::core
