#include "headway/pipeline/backend.hpp"

#include <fmt/printf.h>

#include <cstdio>
#include <map>
#include <stdexcept>

#include "headway/io/atomic_file.hpp"
#include "headway/io/error.hpp"
#include "headway/io/g2o.hpp"
#include "headway/io/manifest.hpp"
#include "headway/io/trajectory_io.hpp"
#include "headway/pipeline/workspace.hpp"

namespace headway::pipeline {
namespace fs = std::filesystem;
namespace {

std::string OptimizeText(const backend::OptimizeSummary& s, std::size_t vertices, std::size_t edges,
                         int composed) {
  std::string buf;
  buf = fmt::sprintf(
      "vertices: %zu\nedges: %zu\ncomposed_initial_vertices: %d\n"
      "initial_cost: %.10g\nfinal_cost: %.10g\ninitial_sesync_objective: %.10g\n"
      "final_sesync_objective: %.10g\niterations: %d\nconverged: %s\n"
      "init_seconds: %.4f\nsolve_seconds: %.4f\ntermination: %s\n",
      vertices, edges, composed, s.initial_cost, s.final_cost, s.initial_objective,
      s.final_objective, s.iterations, s.converged ? "true" : "false", s.init_seconds,
      s.solve_seconds, s.termination.c_str());
  return buf;
}

// Every frame's pose: its odometry relative to the latest keyframe, composed onto that
// keyframe's optimised pose.
core::Trajectory FrameTrajectory(const core::PoseGraph3& graph, const fs::path& ws) {
  const auto odometry = io::ReadTumTrajectory(ws / "odometry.txt");
  const auto keyframes = io::ReadKeyframes(ws / "keyframes.txt");
  core::Trajectory out;
  std::size_t k = 0;
  for (std::size_t i = 0; i < odometry.size(); ++i) {
    while (k + 1 < keyframes.size() && keyframes[k + 1].frame <= i) ++k;
    const auto kf = keyframes.at(k).frame;
    const auto it = graph.vertices.find(static_cast<int>(kf));
    if (it == graph.vertices.end()) throw std::invalid_argument("keyframe without a vertex");
    out.Add(odometry[i].stamp, it->second * (odometry[kf].pose.Inverse() * odometry[i].pose));
  }
  return out;
}

}  // namespace

void ResolveOptimizeNames(OptimizeRequest& r) {
  if (r.loss == "auto") r.loss = fs::is_directory(r.input) ? "cauchy" : "none";
  if (r.weights != "full" && r.weights != "isotropic") {
    throw std::invalid_argument("optimize.weights: full or isotropic, not '" + r.weights + "'");
  }
  if (r.init != "chordal" && r.init != "file") {
    throw std::invalid_argument("optimize.init: chordal or file, not '" + r.init + "'");
  }
  if (r.loss != "none" && r.loss != "huber" && r.loss != "cauchy") {
    throw std::invalid_argument("optimize.loop_loss: auto, none, huber or cauchy, not '" + r.loss +
                                "'");
  }
  r.options.weights =
      r.weights == "isotropic" ? backend::Weights::kIsotropic : backend::Weights::kFull;
  r.options.init = r.init == "file" ? backend::Init::kFile : backend::Init::kChordal;
  r.options.loop_loss = r.loss == "huber"    ? backend::Loss::kHuber
                        : r.loss == "cauchy" ? backend::Loss::kCauchy
                                             : backend::Loss::kNone;
}

OptimizeReport Optimize(const OptimizeRequest& request) {
  const fs::path& input = request.input;
  const bool workspace = fs::is_directory(input);
  fs::path graph_file = request.graph;
  fs::path out = request.out;
  if (workspace) {
    if (graph_file.empty()) {
      graph_file = fs::exists(input / "loops.g2o") ? input / "loops.g2o" : input / "graph.g2o";
    }
    if (out.empty()) out = input;
  } else {
    graph_file = input;
    if (out.empty()) throw std::invalid_argument("an output folder is needed for a plain g2o file");
  }
  if (!fs::exists(graph_file)) {
    throw io::DataError(graph_file, "", "missing: run `headway odometry WS` first");
  }
  // The output folder is made only once the graph read and solved.
  OptimizeReport out_report;
  std::string& report = out_report.text;
  backend::OptimizeSummary& summary = out_report.summary;
  // SE(3) or SE(2) alike: read, check, solve, write; returns the optimised graph.
  auto solve = [&](const auto& file, auto write) {
    if (request.options.weights == backend::Weights::kFull) {
      io::CheckFullInformation(graph_file, file);
    }
    auto r = backend::OptimizePoseGraph(file.graph, request.options);
    fs::create_directories(out);
    write(out / "optimized.g2o", r.graph);
    report = OptimizeText(r.summary, r.graph.vertices.size(), r.graph.edges.size(),
                          file.composed_vertices);
    summary = r.summary;
    return r.graph;
  };
  if (io::DetectG2oDimension(graph_file) == io::G2oDimension::k3D) {
    const core::PoseGraph3 graph =
        solve(io::ReadPoseGraph3(graph_file),
              [](const fs::path& f, const core::PoseGraph3& g) { io::WritePoseGraph3(f, g); });
    if (workspace && fs::exists(input / "odometry.txt") && fs::exists(input / "keyframes.txt")) {
      io::WriteTumTrajectory(out / "trajectory.txt", FrameTrajectory(graph, input));
    }
  } else {
    solve(io::ReadPoseGraph2(graph_file),
          [](const fs::path& f, const core::PoseGraph2& g) { io::WritePoseGraph2(f, g); });
  }
  io::WriteAtomically(out / "optimize_summary.txt", [&](std::ostream& o) { o << report; });
  if (workspace && fs::exists(io::ManifestPath(input))) {
    std::map<std::string, std::string> options{{"optimize.weights", request.weights},
                                               {"optimize.init", request.init},
                                               {"optimize.loop_loss", request.loss}};
    std::vector<std::string> outputs{"optimized.g2o", "optimize_summary.txt"};
    if (fs::exists(out / "trajectory.txt")) outputs.push_back("trajectory.txt");
    io::RecordStage(input, "optimize", options, {graph_file}, outputs);
  }
  return out_report;
}

BodyPoseReport BodyPose(const BodyPoseRequest& request) {
  BodyPoseReport report;
  const fs::path ws = request.workspace;
  const io::Manifest manifest = io::ReadManifest(ws);
  fs::path poses = request.poses;
  if (poses.empty()) poses = DefaultPosesFile(ws);
  const core::Trajectory T_map_camera = io::ReadTumTrajectory(poses);
  if (T_map_camera.empty()) throw io::DataError(poses, "", "no poses");
  std::vector<std::size_t> chosen;
  if (request.keyframes_only && fs::exists(ws / "keyframes.txt")) {
    for (const auto& k : io::ReadKeyframes(ws / "keyframes.txt")) {
      const auto i = T_map_camera.Nearest(k.stamp);
      if (i && std::abs(T_map_camera[*i].stamp - k.stamp) < 1e-4) chosen.push_back(*i);
    }
  } else {
    for (std::size_t i = 0; i < T_map_camera.size(); ++i) chosen.push_back(i);
  }
  std::optional<core::RoadwayDesign> design;
  fs::path roadway = request.roadway;
  if (roadway.empty() && fs::exists(manifest.sequence / "roadway.yaml")) {
    roadway = manifest.sequence / "roadway.yaml";
  }
  if (!roadway.empty()) design = io::ReadRoadwayYaml(roadway);
  const core::Pose3 T_camera_body = manifest.camera.mounting.T_body_camera.Inverse();

  std::optional<backend::ControlFit>& fit = report.fit;
  if (!request.control.empty()) {
    std::vector<Eigen::Vector3d> map, mine;
    for (const auto& p : io::ReadControlPoints(request.control)) {
      map.push_back(p.map);
      mine.push_back(p.mine);
    }
    try {
      fit = backend::FitControlPoints(map, mine);
    } catch (const std::invalid_argument& e) {
      throw io::DataError(request.control, "", e.what());
    }
  }
  std::vector<io::BodyPoseRow>& rows = report.rows;
  std::vector<io::BodyPoseRow> mine_rows;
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
  const fs::path out = request.out.empty() ? ws : request.out;
  fs::create_directories(out);
  io::WriteBodyPoseCsv(out / "body_pose.csv", rows);
  if (fit) {
    io::WriteBodyPoseCsv(out / "body_pose_mine.csv", mine_rows);
    io::WriteControlFit(out / "control_fit.txt", {fit->T_mine_map, fit->rms, fit->max});
  }
  report.poses = poses;
  report.roadway = roadway;
  report.has_design = design.has_value();
  return report;
}

}  // namespace headway::pipeline
