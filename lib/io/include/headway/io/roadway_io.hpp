#pragma once
// roadway.yaml (the design: midline and cross-section), obstacles.yaml (planning obstacles) and
// body_pose.csv (the body pose report), as docs/formats.md describes them.

#include <filesystem>
#include <optional>
#include <vector>

#include "headway/core/roadway.hpp"

namespace headway::io {

// midline: [[x, y, z], ...] (map frame, metres); section: {shape, width, height, arch_radius}.
core::RoadwayDesign ReadRoadwayYaml(const std::filesystem::path& file);
void WriteRoadwayYaml(const std::filesystem::path& file, const core::RoadwayDesign& design);

// A list of {id, polygon: [[x, y], ...] or radius, position: [x, y], appear, vanish, velocity}.
std::vector<core::Obstacle> ReadObstacles(const std::filesystem::path& file);
void WriteObstacles(const std::filesystem::path& file, const std::vector<core::Obstacle>& list);

struct BodyPoseDeviation {
  double chainage = 0.0;           // metres
  double lateral = 0.0;            // metres, right of the midline
  double vertical = 0.0;           // metres, above the midline
  double heading_error_deg = 0.0;  // body yaw minus midline heading
};

struct BodyPoseRow {
  double stamp = 0.0;
  double yaw_deg = 0.0, pitch_deg = 0.0, roll_deg = 0.0;  // R = Rz(yaw) Rx(pitch) Ry(roll)
  double x = 0.0, y = 0.0, z = 0.0;                       // metres, map frame
  std::optional<BodyPoseDeviation> deviation;             // with a roadway design
};

BodyPoseRow ToBodyPoseRow(double stamp, const core::BodyPoseReport& report);

// Surveyed control points: lines `map_x map_y map_z mine_x mine_y mine_z` (metres); at least 3.
struct ControlPoint {
  Eigen::Vector3d map, mine;
};
std::vector<ControlPoint> ReadControlPoints(const std::filesystem::path& file);

// control_fit.txt (written by `pose --control`): `control_points_rms_m`, `control_points_max_m`
// and `T_mine_map: [tx, ty, tz, qx, qy, qz, qw]`, the map frame in the mine survey frame.
struct ControlFitFile {
  core::Pose3 T_mine_map;
  double rms = 0.0, max = 0.0;  // metres
};
void WriteControlFit(const std::filesystem::path& file, const ControlFitFile& fit);
ControlFitFile ReadControlFit(const std::filesystem::path& file);

// Header `timestamp,yaw_deg,pitch_deg,roll_deg,x,y,z,chainage,lateral,vertical,heading_error_deg`.
std::vector<BodyPoseRow> ReadBodyPoseCsv(const std::filesystem::path& file);
void WriteBodyPoseCsv(const std::filesystem::path& file, const std::vector<BodyPoseRow>& rows);

}  // namespace headway::io
