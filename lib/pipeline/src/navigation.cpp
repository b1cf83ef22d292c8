#include "headway/pipeline/navigation.hpp"

#include <fmt/printf.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <utility>

#include "headway/core/frames.hpp"
#include "headway/core/options.hpp"
#include "headway/io/atomic_file.hpp"
#include "headway/io/error.hpp"
#include "headway/io/image_io.hpp"
#include "headway/io/manifest.hpp"
#include "headway/io/map_server.hpp"
#include "headway/io/roadway_io.hpp"
#include "headway/io/trajectory_io.hpp"
#include "headway/pipeline/workspace.hpp"
#include "headway/render/map_images.hpp"

namespace headway::pipeline {
namespace fs = std::filesystem;
namespace {

// First and last keyframe body poses (x, y, body yaw) of a workspace.
std::pair<Eigen::Vector3d, Eigen::Vector3d> KeyframeEnds(const fs::path& ws) {
  const io::Manifest m = io::ReadManifest(ws);
  const core::Trajectory T = io::ReadTumTrajectory(DefaultPosesFile(ws));
  if (T.empty()) throw io::DataError(DefaultPosesFile(ws), "", "no poses for --start/--goal");
  std::vector<double> stamps;
  if (fs::exists(ws / "keyframes.txt")) {
    for (const auto& k : io::ReadKeyframes(ws / "keyframes.txt")) stamps.push_back(k.stamp);
  }
  if (stamps.empty()) stamps = {T.poses().front().stamp, T.poses().back().stamp};
  auto body = [&](double stamp) {
    const core::Pose3 T_map_body =
        T[*T.Nearest(stamp)].pose * m.camera.mounting.T_body_camera.Inverse();
    const auto angles = core::BodyAnglesFromRotation(T_map_body.RotationMatrix());
    return Eigen::Vector3d(T_map_body.translation().x(), T_map_body.translation().y(), angles.yaw);
  };
  return {body(stamps.front()), body(stamps.back())};
}

// The static map the local planner drives in: lethal cells occupied, unknown kept.
core::OccupancyGrid StaticMap(const core::CostGrid& costs) {
  core::OccupancyGrid map(costs.width(), costs.height(), costs.resolution(), costs.origin(), 0);
  for (std::size_t i = 0; i < costs.data().size(); ++i) {
    const std::uint8_t c = costs.data()[i];
    map.data()[i] = c == navigation::kLethal ? 100 : c == navigation::kUnknown ? -1 : 0;
  }
  return map;
}

}  // namespace

core::CostGrid Costmap(const CostmapRequest& request) {
  core::RequireValid(request.options);
  const core::OccupancyGrid map = io::ReadOccupancyMap(request.grid);
  std::vector<core::Obstacle> obstacles;
  if (!request.obstacles.empty()) obstacles = io::ReadObstacles(request.obstacles);
  const core::CostGrid costs =
      navigation::BuildCostmap(map, obstacles, request.time, request.options);
  const fs::path& out = request.out;
  fs::create_directories(out);
  io::WriteCostMap(out / "costmap.yaml", costs);
  render::CostImageLayers layers;
  for (const auto& ob : obstacles) {
    const auto outline = navigation::ObstacleOutline(ob, request.time);
    if (!outline.empty()) layers.obstacles.push_back(outline);
  }
  io::WriteBytesAtomically(out / "costmap.png",
                           io::EncodePicture(render::RenderCostmap(costs, layers)));
  if (fs::exists(io::ManifestPath(out))) {
    std::vector<fs::path> inputs{request.grid};
    if (!request.obstacles.empty()) inputs.emplace_back(request.obstacles);
    io::RecordStage(out, "costmap", FlattenOptions(request.options), inputs,
                    {"costmap.yaml", "costmap.pgm", "costmap.png"});
  }
  return costs;
}

PlanReport Plan(const PlanRequest& request) {
  core::RequireValid(request.options.local);
  const fs::path& out = request.out;
  const bool workspace = fs::exists(io::ManifestPath(out));
  Eigen::Vector3d start, goal;
  if (!request.start || !request.goal) {
    if (!workspace) throw std::invalid_argument("a start and a goal (the output is no workspace)");
    std::tie(start, goal) = KeyframeEnds(out);
  }
  if (request.start) start = *request.start;
  if (request.goal) goal = *request.goal;
  navigation::CostmapOptions cm;
  if (request.footprint) cm.footprint = *request.footprint;
  const core::CostGrid costs = io::ReadCostMap(request.costmap);
  std::vector<core::Obstacle> obstacles;
  fs::path obstacles_file = request.obstacles;
  if (obstacles_file.empty() && workspace) {
    const fs::path seq_obstacles = io::ReadManifest(out).sequence / "obstacles.yaml";
    if (fs::exists(seq_obstacles)) obstacles_file = seq_obstacles;
  }
  if (!obstacles_file.empty()) obstacles = io::ReadObstacles(obstacles_file);

  const auto cell = [&](const Eigen::Vector3d& p, const char* what) {
    const auto c = costs.CellOf(p.head<2>());
    if (!c) {
      throw io::DataError(request.costmap, "",
                          std::string(what) + " (" + std::to_string(p.x()) + ", " +
                              std::to_string(p.y()) + ") lies outside the map");
    }
    return *c;
  };
  PlanReport report;
  const auto t0 = std::chrono::steady_clock::now();
  const auto cells = navigation::PlanCells(costs, cell(start, "--start"), cell(goal, "--goal"),
                                           request.options.global);
  const double global_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  report.global_seconds = global_s;
  if (!cells) {
    throw io::DataError(request.costmap, "",
                        "no path from the start to the goal: every route crosses a "
                        "cost of 253 or more (or unknown cells)");
  }
  const auto path = navigation::PathPoses(costs, *cells, start, goal, request.options.global);
  fs::create_directories(out);
  io::WriteAtomically(out / "path.txt", [&](std::ostream& o) {
    std::string buf;
    for (const auto& p : path) {
      buf = fmt::sprintf("%.4f %.4f %.6f\n", p.x(), p.y(), p.z());
      o << buf;
    }
  });
  std::vector<std::string> outputs{"path.txt", "plan.png", "plan_summary.txt"};
  double& length = report.length;
  for (std::size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).head<2>().norm();
  std::string buf;
  buf = fmt::sprintf(
      "global_planner: %s\nglobal_cost: %.3f\ncells_expanded: %zu\npath_length_m: %.3f\n"
      "seconds_global: %.4f\n",
      request.options.global.astar ? "A*" : "Dijkstra", cells->cost, cells->expanded, length,
      global_s);
  std::string summary = buf;

  render::CostImageLayers layers;
  for (const auto& p : path) layers.global_path.push_back(p.head<2>());
  navigation::LocalRun& local = report.local;
  if (request.options.run_local) {
    local = navigation::RunLocalPlanner(StaticMap(costs), obstacles, path, cm,
                                        request.options.local, request.options.global);
    io::WriteAtomically(out / "local_path.txt", [&](std::ostream& o) {
      for (const auto& s : local.steps) {
        buf = fmt::sprintf("%.3f %.4f %.4f %.6f %.4f %.5f\n", s.t, s.pose.x(), s.pose.y(),
                           s.pose.z(), s.v, s.omega);
        o << buf;
      }
    });
    outputs.push_back("local_path.txt");
    const navigation::LocalRunStats st =
        navigation::Stats(local, request.options.local.control_period);
    double last_footprint = -1e9;
    for (std::size_t i = 0; i < local.steps.size(); ++i) {
      const auto& s = local.steps[i];
      layers.local_path.push_back(s.pose.head<2>());
      if (s.t - last_footprint >= 8.0) {
        layers.footprints.push_back({s.pose, cm.footprint});
        last_footprint = s.t;
      }
      if (i % 25 == 0) {
        for (const auto& outline : local.obstacle_outlines[i]) layers.obstacles.push_back(outline);
      }
    }
    buf = fmt::sprintf(
        "local_outcome: %s\nlocal_reached_goal: %s\nlocal_steps: %zu\n"
        "local_seconds_simulated: %.1f\nlocal_min_clearance_m: %.3f\n"
        "local_max_velocity: %.3f\nlocal_max_acceleration: %.3f\nband_ms_mean: %.2f\n"
        "band_ms_max: %.2f\nobstacles: %zu\nlocal_replans: %d\nlocal_vetoed_steps: %d\n"
        "local_emergency_stops: %d\nlocal_deferred_obstacles: %d\n",
        navigation::OutcomeName(local.outcome), local.reached ? "yes" : "no", local.steps.size(),
        st.seconds, st.min_clearance, st.max_velocity, st.max_acceleration, st.band_ms_mean,
        st.band_ms_max, obstacles.size(), local.replans, local.vetoed_steps, local.emergency_stops,
        local.deferred_obstacles);
    summary += buf;
    if (!local.reached) {
      buf = fmt::sprintf("local_blocked_at_s: %.1f\nlocal_blocked_pose: %.3f %.3f %.4f\n",
                         local.blocked_time, local.blocked_pose.x(), local.blocked_pose.y(),
                         local.blocked_pose.z());
      summary += buf;
    }
  }
  io::WriteBytesAtomically(out / "plan.png",
                           io::EncodePicture(render::RenderCostmap(costs, layers)));
  io::WriteAtomically(out / "plan_summary.txt", [&](std::ostream& o) { o << summary; });
  if (workspace) {
    std::vector<fs::path> inputs{request.costmap};
    if (!obstacles_file.empty()) inputs.push_back(obstacles_file);
    io::RecordStage(out, "plan", FlattenOptions(request.options), inputs, outputs);
  }
  report.cells = *cells;
  return report;
}

}  // namespace headway::pipeline
