// headway odometry WS: camera trajectory from features, matches and depth; keyframes and graph.

#include <cstdio>
#include <filesystem>

#include "commands/commands.hpp"
#include "commands/options_file.hpp"
#include "commands/progress.hpp"
#include "headway/io/atomic_file.hpp"
#include "headway/io/error.hpp"
#include "headway/io/feature_io.hpp"
#include "headway/io/g2o.hpp"
#include "headway/io/manifest.hpp"
#include "headway/io/sequence_frames.hpp"
#include "headway/io/trajectory_io.hpp"
#include "headway/odometry/rgbd_odometry.hpp"

namespace headway::apps {
namespace {

struct OdometryArgs {
  std::string workspace, config;
  odometry::OdometryOptions options;
  bool no_icp = false, dump_config = false, quiet = false, progress = false;
};

std::string Summary(const odometry::OdometryResult& r, double read_seconds) {
  std::size_t with_features = 0;
  double inliers = 0, icp_rms = 0;
  std::size_t icp_frames = 0;
  std::string lost;
  for (std::size_t k = 1; k < r.status.size(); ++k) {
    const auto& s = r.status[k];
    if (s.inliers > 0) ++with_features, inliers += s.inliers;
    if (s.icp_points > 0) ++icp_frames, icp_rms += s.icp_rms;
    if (s.lost) lost += " " + std::to_string(k);
  }
  const std::size_t n = r.trajectory.size();
  char buf[1024];
  std::snprintf(buf, sizeof(buf),
                "frames: %zu\nkeyframes: %zu\nlost_frames: %zu\nregistered_by_features: %zu\n"
                "mean_inliers: %.1f\nicp_frames: %zu\nmean_icp_normalised_residual: %.3f\n"
                "seconds_reading_inputs: %.3f\nseconds_depth_wait: %.3f\n"
                "seconds_keyframe_matching: %.3f\nseconds_ransac: %.3f\n"
                "seconds_icp: %.3f\nseconds_total: %.3f\nframes_per_second: %.1f\n",
                n, r.keyframes.size(), r.lost_frames, with_features,
                with_features ? inliers / with_features : 0.0, icp_frames,
                icp_frames ? icp_rms / icp_frames : 0.0, read_seconds, r.times.depth, r.times.match,
                r.times.ransac, r.times.icp, r.times.total, n / std::max(1e-9, r.times.total));
  std::string text = buf;
  std::snprintf(buf, sizeof(buf),
                "window_pairs: %zu\nwindow_edges: %zu\nwindow_variance_factor: %.3f\n"
                "seconds_window: %.3f\n",
                r.window_pairs, r.window_edges, r.window_variance_factor, r.times.window);
  text += buf;
  if (!lost.empty()) text += "lost:" + lost + "\n";
  return text;
}

void Run(OdometryArgs& a) {
  if (a.no_icp) a.options.icp.enabled = false;
  if (a.dump_config) return DumpOptions(a.options);
  if (a.workspace.empty()) throw CLI::RequiredError("WS");
  const std::filesystem::path ws = a.workspace;
  const auto t0 = std::chrono::steady_clock::now();
  const io::Manifest manifest = io::ReadManifest(ws);
  io::RequireCurrent(ws, manifest, "match", "matches.hwm");
  const io::Sequence seq = io::ReadWorkspaceSequence(manifest);
  const auto frames = io::ReadFeatures(ws / "features.hwf");
  if (!std::filesystem::exists(ws / "matches.hwm")) {
    throw io::DataError(ws / "matches.hwm", "", "missing: run `headway match WS` first");
  }
  const auto matches = io::ReadMatches(ws / "matches.hwm");
  if (frames.size() != seq.frames.size()) {
    throw io::DataError(ws / "features.hwf", "",
                        "holds " + std::to_string(frames.size()) + " frames, the sequence " +
                            std::to_string(seq.frames.size()) + ": run `headway extract` again");
  }
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (frames[i].frame != i) {
      throw io::DataError(ws / "features.hwf", "record " + std::to_string(i),
                          "holds frame " + std::to_string(frames[i].frame) +
                              ": features out of frame order; run `headway extract` again");
    }
  }
  for (std::size_t i = 0; i < matches.size(); ++i) {
    const auto& m = matches[i];
    if (m.frame_b >= frames.size() || m.frame_a >= m.frame_b) {
      throw io::DataError(ws / "matches.hwm", "record " + std::to_string(i),
                          "names frames " + std::to_string(m.frame_a) + " and " +
                              std::to_string(m.frame_b) + " that " +
                              (ws / "features.hwf").string() +
                              " does not have in that order: run `headway match` again");
    }
    for (std::size_t k = 0; k < m.matches.size(); ++k) {
      if (m.matches[k].query >= frames[m.frame_a].keypoints.size() ||
          m.matches[k].train >= frames[m.frame_b].keypoints.size()) {
        throw io::DataError(ws / "matches.hwm", "record " + std::to_string(i),
                            "match " + std::to_string(k) + " names a keypoint that " +
                                (ws / "features.hwf").string() +
                                " does not have: run `headway match` again");
      }
    }
  }
  const double read_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ProgressBar bar("odometry", "frames", !a.quiet || a.progress);
  const odometry::OdometryResult r = odometry::RunOdometry(
      io::SequenceFrames(seq), seq.camera, frames, matches, a.options, bar.Callback());
  bar.Finish();
  io::WriteTumTrajectory(ws / "odometry.txt", r.trajectory);
  io::WriteKeyframes(ws / "keyframes.txt", r.keyframes);
  io::WritePoseGraph3(ws / "graph.g2o", r.graph);
  const std::string summary = Summary(r, read_s);
  io::WriteAtomically(ws / "odometry_summary.txt", [&](std::ostream& o) { o << summary; });
  io::RecordStage(ws, "odometry", FlattenOptions(a.options),
                  {ws / "features.hwf", ws / "matches.hwm"},
                  {"odometry.txt", "keyframes.txt", "graph.g2o", "odometry_summary.txt"});
  if (!a.quiet) {
    std::printf("odometry: %zu frames, %zu keyframes, %zu lost; %.2f s, %.1f frames/s\n",
                r.trajectory.size(), r.keyframes.size(), r.lost_frames, r.times.total,
                r.trajectory.size() / std::max(1e-9, r.times.total));
    for (std::size_t k = 1; k < r.status.size(); ++k) {
      if (r.status[k].lost) std::printf("odometry: frame %zu lost (constant-velocity guess)\n", k);
    }
  }
}

}  // namespace

void AddOdometryCommand(CLI::App& root) {
  auto a = std::make_shared<OdometryArgs>();
  CLI::App* cmd = root.add_subcommand(
      "odometry",
      "RGB-D odometry: RANSAC + SVD on feature matches, point-to-plane ICP on depth; "
      "keyframes by the motion index; writes odometry.txt, keyframes.txt, graph.g2o");
  cmd->add_option("WS", a->workspace, "Workspace with features.hwf and matches.hwm");
  AddConfigOption(cmd, a->config, a->options, "YAML options (section odometry; see --dump-config)");
  cmd->add_option("--keyframe-threshold", a->options.keyframes.threshold,
                  "Motion index (w_t |t| + w_r angle) that makes a keyframe")
      ->capture_default_str();
  cmd->add_flag("--no-icp", a->no_icp, "Features only (RANSAC + SVD), no ICP refinement");
  cmd->add_option("--seed", a->options.seed, "RANSAC seed")->capture_default_str();
  cmd->add_flag("--dump-config", a->dump_config, "Print the options and exit");
  cmd->add_flag("-q,--quiet", a->quiet, "Print nothing on success");
  AddProgressFlag(cmd, &a->progress);
  cmd->callback([a]() { Run(*a); });
}

}  // namespace headway::apps
