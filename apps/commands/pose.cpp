// headway pose WS: the roadheader's body pose (yaw, pitch, roll, position) per keyframe or frame,
// with its deviation from the roadway design and, given control points, in the mine's frame.

#include <cstdio>
#include <filesystem>

#include "commands/commands.hpp"
#include "headway/pipeline/backend.hpp"

namespace headway::apps {
namespace {

struct PoseArgs {
  std::string workspace, poses, roadway, control, frames = "keyframes", out;
  bool quiet = false;
};

void Run(const PoseArgs& a) {
  if (a.workspace.empty()) throw CLI::RequiredError("WS");
  const pipeline::BodyPoseReport r = pipeline::BodyPose(
      {a.workspace, a.poses, a.roadway, a.control, a.out, a.frames == "keyframes"});
  const auto& rows = r.rows;
  const auto& fit = r.fit;
  if (!a.quiet) {
    std::printf("pose: %zu poses from %s%s%s\n", rows.size(), r.poses.filename().c_str(),
                r.has_design ? ", deviation from " : "",
                r.has_design ? r.roadway.filename().c_str() : "");
    if (fit) std::printf("pose: control fit rms %.4f m, max %.4f m\n", fit->rms, fit->max);
    if (!rows.empty()) {
      const auto& last = rows.back();
      std::printf("pose: last: yaw %.3f pitch %.3f roll %.3f deg, x %.3f y %.3f z %.3f m\n",
                  last.yaw_deg, last.pitch_deg, last.roll_deg, last.x, last.y, last.z);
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
