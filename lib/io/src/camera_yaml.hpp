#pragma once
// The camera block shared by camera.yaml and the workspace manifest.

#include "headway/io/sequence.hpp"
#include "yaml_util.hpp"

namespace headway::io::internal {

// Reads fx fy cx cy [depth_scale width height distortion T_body_camera T_body_laser] from `map`
// (which keeps track of the keys it used) and validates the intrinsics.
CameraConfig CameraFromYaml(const YamlMap& map);
// Emits the same keys as a YAML map.
void EmitCamera(YAML::Emitter& out, const CameraConfig& camera);

}  // namespace headway::io::internal
