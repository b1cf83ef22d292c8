// headway_bench_navigation: Dijkstra and A* on a 2000 x 2000 cost map (random obstacles with
// inflation, corner to corner), and one timed-elastic-band optimisation of about 50 poses bending
// around an obstacle. Prints wall times; a measurement, not a test.

#include <chrono>
#include <cstdio>
#include <random>

#include "headway/navigation/costmap.hpp"
#include "headway/navigation/global_planner.hpp"
#include "headway/navigation/local_planner.hpp"

using namespace headway;
using Clock = std::chrono::steady_clock;

static double Ms(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

int main() {
  // 2000 x 2000 cells of 5 cm: 100 m x 100 m with 400 random boxes.
  core::OccupancyGrid map(2000, 2000, 0.05, {0, 0}, 0);
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> pos(50, 1950), size(4, 30);
  for (int k = 0; k < 400; ++k) {
    const int x = pos(rng), y = pos(rng), w = size(rng), h = size(rng);
    for (int j = y; j < std::min(2000, y + h); ++j)
      for (int i = x; i < std::min(2000, x + w); ++i) map.at(i, j) = 100;
  }
  navigation::CostmapOptions cm;
  cm.footprint = {{-0.3, -0.3}, {0.3, -0.3}, {0.3, 0.3}, {-0.3, 0.3}};
  cm.inflation_radius = 1.0;
  auto t = Clock::now();
  const core::CostGrid costs = navigation::BuildCostmap(map, {}, 0.0, cm);
  std::printf("costmap 2000x2000 with inflation: %.1f ms\n", Ms(t));
  for (int astar = 0; astar < 2; ++astar) {
    navigation::GlobalPlannerOptions o;
    o.astar = astar;
    t = Clock::now();
    const auto p = navigation::PlanCells(costs, {10, 10}, {1990, 1990}, o);
    std::printf("%s 2000x2000 corner to corner: %.1f ms, %zu cells expanded, cost %.0f\n",
                astar ? "A*" : "Dijkstra", Ms(t), p ? p->expanded : 0, p ? p->cost : -1.0);
  }

  // One TEB optimisation: 50 poses 0.25 m apart along +Y past a disc 0.4 m off the line.
  core::OccupancyGrid room(200, 400, 0.05, {-5, -2}, 0);
  for (int y = 0; y < 400; ++y)
    for (int x = 0; x < 200; ++x)
      if (x < 4 || x >= 196) room.at(x, y) = 100;
  core::Obstacle ob;
  ob.radius = 0.5;
  ob.position = {0.4, 8.0};
  navigation::CostmapOptions big;  // the roadheader's footprint
  const core::CostGrid room_costs = navigation::BuildCostmap(room, {ob}, 0.0, big);
  const navigation::ClearanceField field(room_costs);
  navigation::Band band;
  std::vector<Eigen::Vector2d> via;
  for (int i = 0; i < 50; ++i) {
    band.poses.emplace_back(0.0, 2.0 + 0.25 * i, M_PI / 2);
    via.emplace_back(0.0, 2.0 + 0.25 * i);
  }
  band.dt.assign(49, 0.5);
  navigation::LocalPlannerOptions lo;
  double best = 1e9, sum = 0;
  const int runs = 20;
  for (int r = 0; r < runs; ++r) {
    t = Clock::now();
    const auto out = navigation::OptimizeBand(band, via, field, big.footprint, 0.3, lo);
    const double ms = Ms(t);
    best = std::min(best, ms);
    sum += ms;
    if (r == 0) {
      double dev = 0;
      for (const auto& p : out.poses) dev = std::max(dev, std::abs(p.x()));
      std::printf("TEB: 50 poses, %d iterations, lateral deviation %.2f m\n", lo.iterations, dev);
    }
  }
  std::printf("TEB optimisation of 50 poses: %.1f ms mean, %.1f ms best over %d runs\n", sum / runs,
              best, runs);
  return 0;
}
