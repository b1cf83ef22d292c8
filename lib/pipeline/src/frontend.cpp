#include "headway/pipeline/frontend.hpp"

#include <fmt/printf.h>

#include <chrono>
#include <cstdio>
#include <utility>
#include <vector>

#include "headway/io/atomic_file.hpp"
#include "headway/io/error.hpp"
#include "headway/io/feature_io.hpp"
#include "headway/io/g2o.hpp"
#include "headway/io/manifest.hpp"
#include "headway/io/run_cache.hpp"
#include "headway/io/sequence_frames.hpp"
#include "headway/io/trajectory_io.hpp"
#include "headway/odometry/color_calibration.hpp"
#include "headway/pipeline/workspace.hpp"

namespace headway::pipeline {
namespace fs = std::filesystem;
namespace {

double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// odometry_summary.txt.
std::string OdometrySummary(const odometry::OdometryResult& r, double read_seconds) {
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
  std::string buf;
  buf = fmt::sprintf(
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
  buf = fmt::sprintf(
      "window_pairs: %zu\nwindow_edges: %zu\nwindow_variance_factor: %.3f\n"
      "seconds_window: %.3f\n",
      r.window_pairs, r.window_edges, r.window_variance_factor, r.times.window);
  text += buf;
  if (!lost.empty()) text += "lost:" + lost + "\n";
  return text;
}

// Features and matches that belong to the workspace's sequence, in order; else a DataError
// naming the file and record.
void CheckFeaturesAndMatches(const fs::path& ws, const io::Sequence& seq,
                             const std::vector<core::FrameFeatures>& frames,
                             const std::vector<core::FrameMatches>& matches) {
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
}

// features.hwf through the run's cache when there is one, else read into `read`.
const std::vector<core::FrameFeatures>& FeaturesOf(const fs::path& file, io::RunCache* cache,
                                                   std::vector<core::FrameFeatures>& read) {
  if (cache) return cache->Features(file);
  read = io::ReadFeatures(file);
  return read;
}

// matches.hwm, the same way.
const std::vector<core::FrameMatches>& MatchesOf(const fs::path& file, io::RunCache* cache,
                                                 std::vector<core::FrameMatches>& read) {
  if (cache) return cache->Matches(file);
  read = io::ReadMatches(file);
  return read;
}

}  // namespace

ExtractReport Extract(const fs::path& sequence, const fs::path& ws,
                      const features::ExtractOptions& options, const core::ProgressFn& progress,
                      io::RunCache* cache) {
  io::DepthCache* depth_cache = cache ? &cache->depth : nullptr;
  io::Sequence seq = io::ReadSequence(sequence);
  ExtractReport report;
  report.camera_source = seq.camera_source;
  // One pinhole given: find out whether colour is registered to depth, and if it is not, lift
  // the keypoints through the colour camera's own pinhole, which the manifest then keeps.
  // Its sampled frames' features are already extract's, through the pinhole it decided on.
  // Not asked where the source says depth is registered (the TUM preset).
  std::vector<core::FrameFeatures> known;
  if (!seq.camera.intrinsics.color && !seq.depth_registered && options.color_calibration.enabled) {
    odometry::ColorFocalEstimate c = odometry::EstimateColorFocal(
        io::SequenceFrames(seq, depth_cache), seq.camera.intrinsics, options);
    if (c.applied) seq.camera.intrinsics.color = c.color;
    known = std::move(c.sampled);
    report.color_focal_summary = c.summary;
  }
  report.result =
      features::ExtractFeatures(io::SequenceFrames(seq, depth_cache), seq.camera.intrinsics,
                                options, progress, std::move(known));
  fs::create_directories(ws);
  if (cache) {
    cache->WriteFeatures(ws / "features.hwf", report.result.frames);
  } else {
    io::WriteFeatures(ws / "features.hwf", report.result.frames);
  }
  io::Manifest m;
  if (fs::exists(io::ManifestPath(ws))) m = io::ReadManifest(ws);
  m.sequence = seq.root;
  m.camera = seq.camera;
  io::WriteManifest(ws, m);
  std::vector<fs::path> inputs;
  for (const char* f : {"rgb.txt", "depth.txt", "associations.txt", "camera.yaml"}) {
    if (fs::exists(seq.root / f)) inputs.push_back(seq.root / f);
  }
  io::RecordStage(ws, "extract", FlattenOptions(options), inputs, {"features.hwf"});
  return report;
}

MatchReport Match(const fs::path& ws, const features::MatchOptions& options,
                  const core::ProgressFn& progress, io::RunCache* cache) {
  io::ReadManifest(ws);  // a workspace made by extract
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<core::FrameFeatures> read;
  const auto& frames = FeaturesOf(ws / "features.hwf", cache, read);
  const auto pairs = features::MatchSequence(frames, options, progress);
  if (cache) {
    cache->WriteMatches(ws / "matches.hwm", pairs);
  } else {
    io::WriteMatches(ws / "matches.hwm", pairs);
  }
  io::RecordStage(ws, "match", FlattenOptions(options), {ws / "features.hwf"}, {"matches.hwm"});
  MatchReport report;
  report.seconds = Since(t0);
  report.frames = frames.size();
  report.pairs = pairs.size();
  for (const auto& p : pairs) report.matches += p.matches.size();
  return report;
}

OdometryReport Odometry(const fs::path& ws, const odometry::OdometryOptions& options,
                        const core::ProgressFn& progress, io::RunCache* cache) {
  const auto t0 = std::chrono::steady_clock::now();
  const io::Manifest manifest = io::ReadManifest(ws);
  io::RequireCurrent(ws, manifest, "match", "matches.hwm");
  const io::Sequence seq = io::ReadWorkspaceSequence(manifest);
  std::vector<core::FrameFeatures> read_frames;
  const auto& frames = FeaturesOf(ws / "features.hwf", cache, read_frames);
  if (!fs::exists(ws / "matches.hwm")) {
    throw io::DataError(ws / "matches.hwm", "", "missing: run `headway match WS` first");
  }
  std::vector<core::FrameMatches> read_matches;
  const auto& matches = MatchesOf(ws / "matches.hwm", cache, read_matches);
  io::DepthCache* depth_cache = cache ? &cache->depth : nullptr;
  CheckFeaturesAndMatches(ws, seq, frames, matches);
  OdometryReport report;
  report.read_seconds = Since(t0);
  report.result = odometry::RunOdometry(io::SequenceFrames(seq, depth_cache), seq.camera, frames,
                                        matches, options, progress);
  const odometry::OdometryResult& r = report.result;
  io::WriteTumTrajectory(ws / "odometry.txt", r.trajectory);
  io::WriteKeyframes(ws / "keyframes.txt", r.keyframes);
  io::WritePoseGraph3(ws / "graph.g2o", r.graph);
  const std::string summary = OdometrySummary(r, report.read_seconds);
  io::WriteAtomically(ws / "odometry_summary.txt", [&](std::ostream& o) { o << summary; });
  io::RecordStage(ws, "odometry", FlattenOptions(options),
                  {ws / "features.hwf", ws / "matches.hwm"},
                  {"odometry.txt", "keyframes.txt", "graph.g2o", "odometry_summary.txt"});
  return report;
}

LoopcloseReport Loopclose(const fs::path& ws, const fs::path& vocabulary_file,
                          const loopclose::LoopOptions& options, const core::ProgressFn& progress,
                          io::RunCache* cache) {
  const io::Manifest manifest = io::ReadManifest(ws);
  const io::Sequence seq = io::ReadWorkspaceSequence(manifest);
  std::vector<core::FrameFeatures> read_frames;
  const auto& frames = FeaturesOf(ws / "features.hwf", cache, read_frames);
  io::DepthCache* depth_cache = cache ? &cache->depth : nullptr;
  if (!fs::exists(ws / "graph.g2o")) {
    throw io::DataError(ws / "graph.g2o", "", "missing: run `headway odometry WS` first");
  }
  const auto graph = io::ReadPoseGraph3(ws / "graph.g2o").graph;
  const auto keyframes = io::ReadKeyframes(ws / "keyframes.txt");
  const core::Vocabulary vocabulary = io::ReadVocabulary(vocabulary_file);
  LoopcloseReport report;
  report.keyframes = keyframes.size();
  report.result =
      loopclose::DetectLoops(io::SequenceFrames(seq, depth_cache), seq.camera.intrinsics, frames,
                             keyframes, graph, vocabulary, options, {}, progress);
  core::PoseGraph3 with_loops = graph;
  std::string table = "# from to score inliers\n";
  for (const auto& l : report.result.loops) {
    with_loops.edges.push_back({l.from, l.to, l.T_from_to, l.information});
    std::string buf;
    buf = fmt::sprintf("%d %d %.4f %d\n", l.from, l.to, l.score, l.inliers);
    table += buf;
  }
  io::WritePoseGraph3(ws / "loops.g2o", with_loops);
  io::WriteAtomically(ws / "loops.txt", [&](std::ostream& o) { o << table; });
  io::RecordStage(ws, "loopclose", FlattenOptions(options),
                  {ws / "features.hwf", ws / "graph.g2o", ws / "keyframes.txt", vocabulary_file},
                  {"loops.g2o", "loops.txt"});
  return report;
}

}  // namespace headway::pipeline
