// headway_bench_scenarios [--count N] [--seed S] [--first K] [--pictures DIR]: the local planner
// in closed loop on N seeded simulated roadways (sim/navigation_scenario.hpp: parked and driving
// shuttle cars, a person crossing, a pallet). Per scenario: the global path on the inflated cost
// map, then the timed-elastic-band run; an independent audit re-checks every executed pose's
// exact footprint against the walls and the obstacles present then. Prints one line a scenario
// and the totals: reached / blocked / no path / collided, time to goal against the global path's
// length at the speed limit, band ms per cycle. A measurement; it exits non-zero only when a
// collision is found (that is a defect, never a timing).

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "headway/io/atomic_file.hpp"
#include "headway/io/image_io.hpp"
#include "headway/navigation/closed_loop.hpp"
#include "headway/navigation/collision.hpp"
#include "headway/navigation/costmap.hpp"
#include "headway/navigation/global_planner.hpp"
#include "headway/render/map_images.hpp"
#include "headway/sim/navigation_scenario.hpp"

using namespace headway;

int main(int argc, char** argv) {
  int count = 60, first = 0;
  std::uint64_t seed = 1;
  std::string pictures;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--count")
      count = std::atoi(v.c_str());
    else if (k == "--seed")
      seed = std::strtoull(v.c_str(), nullptr, 10);
    else if (k == "--first")
      first = std::atoi(v.c_str());
    else if (k == "--pictures")
      pictures = v;
    else {
      std::fprintf(stderr, "usage: %s [--count N] [--seed S] [--first K] [--pictures DIR]\n",
                   argv[0]);
      return 2;
    }
  }
  if (!pictures.empty()) std::filesystem::create_directories(pictures);
  const sim::NavigationScenarioOptions so;
  const navigation::CostmapOptions cm;
  const navigation::GlobalPlannerOptions go;
  navigation::LocalPlannerOptions lo;
  lo.max_time = 600.0;
  int reached = 0, blocked = 0, blocked_with_way = 0, blocked_with_rect = 0, no_path = 0,
      collided = 0;
  double ratio_sum = 0.0, ms_sum = 0.0, ms_max = 0.0, min_clear = 1e9;
  long cycles = 0;
  std::printf("%-42s %-8s %8s %8s %8s %7s %7s %5s %5s %5s\n", "scenario", "outcome", "time_s",
              "ideal_s", "clear_m", "ms_mean", "ms_max", "veto", "estop", "back");
  for (int k = first; k < first + count; ++k) {
    const sim::NavigationScenario s = sim::MakeNavigationScenario(so, seed, k);
    const core::CostGrid costs = navigation::BuildCostmap(s.map, {}, 0.0, cm);
    const auto cs = costs.CellOf(s.start.head<2>()), cg = costs.CellOf(s.goal.head<2>());
    const auto cells = navigation::PlanCells(costs, *cs, *cg, go);
    if (!cells) {
      ++no_path;
      std::printf("%-42s %-8s\n", s.name.c_str(), "no_path");
      continue;
    }
    const auto path = navigation::PathPoses(costs, *cells, s.start, s.goal, go);
    // Is there a way past the obstacles that stay (velocity 0, never vanishing) for a disc of
    // the footprint's inscribed radius plus min_clearance? If not, `blocked` is the only right
    // answer (if so, a way may still not exist for the long machine in a bend).
    navigation::CostmapOptions padded = cm;
    for (auto& q : padded.footprint)
      q += lo.min_clearance * Eigen::Vector2d(q.x() > 0 ? 1 : -1, q.y() > 0 ? 1 : -1);
    std::vector<core::Obstacle> staying;
    for (auto ob : s.obstacles) {
      if (ob.velocity.squaredNorm() == 0.0 && ob.vanish > 1e8)
        ob.appear = 0.0, staying.push_back(ob);
    }
    const core::CostGrid padded_costs = navigation::BuildCostmap(s.map, staying, 0.0, padded);
    const auto way_cells = navigation::PlanCells(padded_costs, *cs, *cg, go);
    // ... and does the machine's own rectangle, headed along that path, keep min_clearance
    // everywhere on it? (Sufficient for a machine that follows the path exactly.)
    bool rectangle_way = false;
    if (way_cells) {
      const auto way_path = navigation::PathPoses(padded_costs, *way_cells, s.start, s.goal, go);
      std::vector<navigation::Polygon> outlines;
      for (const auto& ob : staying) outlines.push_back(navigation::ObstacleOutline(ob, 0.0));
      const core::CostGrid walls0 = navigation::StaticLayer(s.map, cm);
      const navigation::CollisionChecker fit(walls0, cm.footprint);
      rectangle_way = true;
      for (std::size_t i = 1; i + 1 < way_path.size() && rectangle_way; ++i)
        rectangle_way = fit.Clearance(way_path[i], outlines) >= lo.min_clearance;
    }
    const bool way = way_cells.has_value();
    double length = 0.0;
    for (std::size_t i = 1; i < path.size(); ++i)
      length += (path[i] - path[i - 1]).head<2>().norm();
    const navigation::LocalRun run =
        navigation::RunLocalPlanner(s.map, s.obstacles, path, cm, lo, go);
    const navigation::LocalRunStats st = navigation::Stats(run, lo.control_period);
    // The audit: every executed pose against the walls (each lethal cell a square) and the
    // obstacles present at that step, from the recorded outlines.
    const core::CostGrid walls = navigation::StaticLayer(s.map, cm);
    const navigation::CollisionChecker audit(walls, cm.footprint);
    double worst = 1e9;
    for (std::size_t i = 0; i < run.steps.size(); ++i)
      worst = std::min(worst, audit.Clearance(run.steps[i].pose, run.obstacle_outlines[i]));
    const bool hit = worst < 0.0;
    collided += hit;
    const double ideal = length / lo.max_velocity;
    const char* outcome = hit ? "COLLIDED" : navigation::OutcomeName(run.outcome);
    if (!hit && run.reached) ++reached, ratio_sum += st.seconds / ideal;
    if (!hit && !run.reached)
      ++blocked, blocked_with_way += way, blocked_with_rect += rectangle_way;
    for (const auto& step : run.steps) ms_sum += step.band_ms;
    cycles += static_cast<long>(run.steps.size());
    ms_max = std::max(ms_max, st.band_ms_max);
    min_clear = std::min(min_clear, worst);
    std::printf("%-42s %-8s %8.1f %8.1f %8.3f %7.2f %7.2f %5d %5d %5d", s.name.c_str(), outcome,
                st.seconds, ideal, worst, st.band_ms_mean, st.band_ms_max, run.vetoed_steps,
                run.emergency_stops, run.backups);
    if (!run.reached)
      std::printf("  blocked at %.1f s (%.2f, %.2f)%s", run.blocked_time, run.blocked_pose.x(),
                  run.blocked_pose.y(),
                  rectangle_way ? ", though the machine fits past along a path"
                  : way         ? ", a disc fits past, the machine not along its path"
                                : ", no way past");
    std::printf("\n");
    if (!pictures.empty()) {
      render::CostImageLayers layers;
      for (const auto& p : path) layers.global_path.push_back(p.head<2>());
      double last = -1e9;
      for (std::size_t i = 0; i < run.steps.size(); ++i) {
        layers.local_path.push_back(run.steps[i].pose.head<2>());
        if (run.steps[i].t - last >= 8.0) {
          layers.footprints.push_back({run.steps[i].pose, cm.footprint});
          last = run.steps[i].t;
        }
        if (i % 25 == 0)
          for (const auto& o : run.obstacle_outlines[i]) layers.obstacles.push_back(o);
      }
      char name[64];
      std::snprintf(name, sizeof(name), "scenario_%03d.png", k);
      io::WriteBytesAtomically(std::filesystem::path(pictures) / name,
                               io::EncodePicture(render::RenderCostmap(costs, layers)));
    }
  }
  std::printf(
      "\nscenarios %d: reached %d, blocked %d (a disc fits past in %d of them, the machine "
      "along that path in %d), no path %d, collided %d\n",
      count, reached, blocked, blocked_with_way, blocked_with_rect, no_path, collided);
  std::printf("time to goal / (global path length / max_velocity): mean %.2f over %d reached\n",
              reached ? ratio_sum / reached : 0.0, reached);
  std::printf("band ms per cycle: mean %.2f, max %.2f over %ld cycles; min clearance %.3f m\n",
              cycles ? ms_sum / cycles : 0.0, ms_max, cycles, min_clear);
  return collided == 0 ? 0 : 1;
}
