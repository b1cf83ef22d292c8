#include "camera_yaml.hpp"

#include <string>

namespace headway::io::internal {

CameraConfig CameraFromYaml(const YamlMap& map) {
  CameraConfig camera;
  auto& k = camera.intrinsics;
  k.fx = map.Double("fx");
  k.fy = map.Double("fy");
  k.cx = map.Double("cx");
  k.cy = map.Double("cy");
  k.depth_scale = map.Double("depth_scale", k.depth_scale);
  // No camera has rows or columns of more than 32768 pixels; past int they would wrap.
  for (const char* key : {"width", "height"}) {
    if (!map.Has(key)) continue;
    const long long v = map.Int(key);
    if (v < 1 || v > 32768)
      map.Fail(map.Get(key), std::string("'") + key + "' must be 1..32768 pixels");
  }
  k.width = static_cast<int>(map.Int("width", k.width));
  k.height = static_cast<int>(map.Int("height", k.height));
  k.size_given = map.Has("width") && map.Has("height");
  if (map.Has("distortion")) {
    const auto d = map.Doubles("distortion");
    if (d.size() != 5 && d.size() != 4) {
      map.Fail(map.Get("distortion"), "'distortion' must be [k1, k2, p1, p2, k3]");
    }
    for (std::size_t i = 0; i < d.size(); ++i) k.distortion[i] = d[i];
  }
  if (map.Has("color_fx") || map.Has("color_fy") || map.Has("color_cx") || map.Has("color_cy")) {
    k.color = core::Pinhole{map.Double("color_fx"), map.Double("color_fy"), map.Double("color_cx"),
                            map.Double("color_cy")};
  }
  if (map.Has("T_body_camera")) camera.mounting.T_body_camera = map.Pose("T_body_camera");
  if (map.Has("T_body_laser")) camera.mounting.T_body_laser = map.Pose("T_body_laser");
  std::string why;
  if (!k.IsValid(&why)) throw DataError(map.file(), "", why);
  return camera;
}

void EmitCamera(YAML::Emitter& out, const CameraConfig& camera) {
  const auto& k = camera.intrinsics;
  out << YAML::BeginMap;
  out << YAML::Key << "fx" << YAML::Value << k.fx;
  out << YAML::Key << "fy" << YAML::Value << k.fy;
  out << YAML::Key << "cx" << YAML::Value << k.cx;
  out << YAML::Key << "cy" << YAML::Value << k.cy;
  out << YAML::Key << "depth_scale" << YAML::Value << k.depth_scale;
  out << YAML::Key << "width" << YAML::Value << k.width;
  out << YAML::Key << "height" << YAML::Value << k.height;
  if (k.color) {
    out << YAML::Key << "color_fx" << YAML::Value << k.color->fx;
    out << YAML::Key << "color_fy" << YAML::Value << k.color->fy;
    out << YAML::Key << "color_cx" << YAML::Value << k.color->cx;
    out << YAML::Key << "color_cy" << YAML::Value << k.color->cy;
  }
  out << YAML::Key << "distortion" << YAML::Value;
  EmitDoubles(out, {k.distortion.begin(), k.distortion.end()});
  out << YAML::Key << "T_body_camera" << YAML::Value;
  EmitPose(out, camera.mounting.T_body_camera);
  out << YAML::Key << "T_body_laser" << YAML::Value;
  EmitPose(out, camera.mounting.T_body_laser);
  out << YAML::EndMap;
}

}  // namespace headway::io::internal
