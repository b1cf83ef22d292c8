// headway pose WS: the roadheader's body pose (yaw, pitch, roll, position) per keyframe or frame,
// with its deviation from the roadway design and, given control points, in the mine's frame.

#include <cstdio>
#include <filesystem>

#include "commands/commands.hpp"
#include "commands/workspace.hpp"
#include "headway/backend/control_fit.hpp"
#include "headway/io/atomic_file.hpp"
#include "headway/io/error.hpp"
#include "headway/io/manifest.hpp"
#include "headway/io/roadway_io.hpp"
#include "headway/io/trajectory_io.hpp"

namespace headway::apps {
namespace fs = std::filesystem;
namespace {

struct PoseArgs {
  std::string workspace, poses, roadway, control, frames = "keyframes", out;
  bool quiet = false;
};

void Run(const PoseArgs& a) {
  if (a.workspace.empty()) throw CLI::RequiredError("WS");
  const fs::path ws = a.workspace;
  const io::Manifest manifest = io::ReadManifest(ws);
  fs::path poses = a.poses;
  if (poses.empty()) poses = DefaultPosesFile(ws);
  const core::Trajectory T_map_camera = io::ReadTumTrajectory(poses);
  if (T_map_camera.empty()) throw io::DataError(poses, "", "no poses");
  std::vector<std::size_t> chosen;
  if (a.frames == "keyframes" && fs::exists(ws / "keyframes.txt")) {
    for (const auto& k : io::ReadKeyframes(ws / "keyframes.txt")) {
      const auto i = T_map_camera.Nearest(k.stamp);
      if (i && std::abs(T_map_camera[*i].stamp - k.stamp) < 1e-4) chosen.push_back(*i);
    }
  } else {
    for (std::size_t i = 0; i < T_map_camera.size(); ++i) chosen.push_back(i);
  }
  std::optional<core::RoadwayDesign> design;
  fs::path roadway = a.roadway;
  if (roadway.empty() && fs::exists(manifest.sequence / "roadway.yaml")) {
    roadway = manifest.sequence / "roadway.yaml";
  }
  if (!roadway.empty()) design = io::ReadRoadwayYaml(roadway);
  const core::Pose3 T_camera_body = manifest.camera.mounting.T_body_camera.Inverse();

  std::optional<backend::ControlFit> fit;
  if (!a.control.empty()) {
    std::vector<Eigen::Vector3d> map, mine;
    for (const auto& p : io::ReadControlPoints(a.control)) {
      map.push_back(p.map);
      mine.push_back(p.mine);
    }
    try {
      fit = backend::FitControlPoints(map, mine);
    } catch (const std::invalid_argument& e) {
      throw io::DataError(a.control, "", e.what());
    }
  }
  std::vector<io::BodyPoseRow> rows, mine_rows;
  for (std::size_t i : chosen) {
    const core::Pose3 T_map_body = T_map_camera[i].pose * T_camera_body;
    const double stamp = T_map_camera[i].stamp;
    rows.push_back(
        io::ToBodyPoseRow(stamp, core::ReportBodyPose(T_map_body, design ? &*design : nullptr)));
    if (fit) {
      io::BodyPoseRow m =
          io::ToBodyPoseRow(stamp, core::ReportBodyPose(fit->T_mine_map * T_map_body, nullptr));
      m.deviation = rows.back().deviation;  // the design is in the map frame
      mine_rows.push_back(m);
    }
  }
  const fs::path out = a.out.empty() ? ws : fs::path(a.out);
  fs::create_directories(out);
  io::WriteBodyPoseCsv(out / "body_pose.csv", rows);
  if (fit) {
    io::WriteBodyPoseCsv(out / "body_pose_mine.csv", mine_rows);
    char buf[256];
    std::snprintf(buf, sizeof(buf), "control_points_rms_m: %.6f\ncontrol_points_max_m: %.6f\n",
                  fit->rms, fit->max);
    const std::string text = buf;
    io::WriteAtomically(out / "control_fit.txt", [&](std::ostream& o) { o << text; });
  }
  if (!a.quiet) {
    std::printf("pose: %zu poses from %s%s%s\n", rows.size(), poses.filename().c_str(),
                design ? ", deviation from " : "", design ? roadway.filename().c_str() : "");
    if (fit) std::printf("pose: control fit rms %.4f m, max %.4f m\n", fit->rms, fit->max);
    if (!rows.empty()) {
      const auto& r = rows.back();
      std::printf("pose: last: yaw %.3f pitch %.3f roll %.3f deg, x %.3f y %.3f z %.3f m\n",
                  r.yaw_deg, r.pitch_deg, r.roll_deg, r.x, r.y, r.z);
    }
  }
}

}  // namespace

void AddPoseCommand(CLI::App& root) {
  auto a = std::make_shared<PoseArgs>();
  CLI::App* cmd = root.add_subcommand(
      "pose",
      "The roadheader's body pose: yaw, pitch, roll (R = Rz Rx Ry, degrees) and position "
      "in the map frame, deviation from the roadway design, and in the mine's frame "
      "from surveyed control points; writes body_pose.csv");
  cmd->add_option("WS", a->workspace, "Workspace (camera mounting from its manifest)");
  cmd->add_option("--poses", a->poses,
                  "Camera trajectory (default: trajectory.txt, else odometry.txt)");
  cmd->add_option("--frames", a->frames, "keyframes or all")
      ->capture_default_str()
      ->check(CLI::IsMember({"keyframes", "all"}));
  cmd->add_option("--roadway", a->roadway, "Roadway design (default: the sequence's roadway.yaml)");
  cmd->add_option("--control", a->control, "Control points: map x y z and mine x y z a line");
  cmd->add_option("--out", a->out, "Output folder (default: the workspace)");
  cmd->add_flag("-q,--quiet", a->quiet, "Print nothing on success");
  cmd->callback([a]() { Run(*a); });
}

}  // namespace headway::apps
