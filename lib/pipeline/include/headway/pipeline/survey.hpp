#pragma once
// The survey outputs of a workspace: cross-section profiles against the roadway design
// (profiles.csv, profiles_summary.txt, profiles.svg, deviation.ply) and the cloud exported for
// survey software (LAS 1.4, PLY), in the map frame or the mine survey frame.

#include <filesystem>

#include "headway/survey/profile.hpp"

namespace headway::pipeline {

struct ProfileRequest {
  std::filesystem::path workspace;
  std::filesystem::path design;  // roadway.yaml; empty: the sequence's
  std::filesystem::path out;     // empty: the workspace
  survey::ProfileOptions options;
};

struct ProfileReport {
  survey::ProfileResult result;  // without the sections' samples
  std::filesystem::path design, cloud;
  std::string summary;  // profiles_summary.txt
};

// Reads WS/cloud.pcd (after `octree`) and the design; throws io::DataError when either is
// missing or the cloud has no point near the design.
ProfileReport Profile(const ProfileRequest& request);

// The design `run` and `profile` use by default: the sequence's roadway.yaml, or empty.
std::filesystem::path DefaultDesign(const std::filesystem::path& workspace);

struct ExportRequest {
  std::filesystem::path workspace;
  std::filesystem::path las, ply;  // either or both
  // The frame: "auto" (the mine survey frame when WS/control_fit.txt holds a fit from
  // `pose --control`, else the map frame), "map" or "mine".
  std::string frame = "auto";
};

struct ExportReport {
  std::size_t points = 0;
  std::string frame;  // map or mine
};

ExportReport Export(const ExportRequest& request);

}  // namespace headway::pipeline
