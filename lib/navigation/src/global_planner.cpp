#include "headway/navigation/global_planner.hpp"

#include <cmath>
#include <limits>
#include <queue>

#include "headway/core/pose.hpp"
#include "headway/navigation/costmap.hpp"

namespace headway::navigation {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool Traversable(const core::CostGrid& g, int x, int y, const GlobalPlannerOptions& o) {
  if (!g.Contains(x, y)) return false;
  const std::uint8_t c = g.at(x, y);
  if (c == kUnknown) return o.allow_unknown;
  return c <= o.max_cost;
}

double CellCost(const core::CostGrid& g, int x, int y) {
  const std::uint8_t c = g.at(x, y);
  return c == kUnknown ? kInscribed - 1 : c;  // unknown, where allowed, as the worst free cost
}

// Cost per cell of length of entering a traversable cell, rounded to float once so that the
// planner's compact table and StepCost agree exactly.
double EnterCost(const core::CostGrid& g, int x, int y, const GlobalPlannerOptions& o) {
  return static_cast<float>(o.neutral_cost + o.cost_factor * CellCost(g, x, y));
}

// The straight segment between two cells costs no more than `budget` and stays traversable.
double SegmentCost(const core::CostGrid& g, const Eigen::Vector2i& a, const Eigen::Vector2i& b,
                   const GlobalPlannerOptions& o) {
  const int n = std::max(std::abs(b.x() - a.x()), std::abs(b.y() - a.y()));
  if (n == 0) return 0.0;
  const double length = (b - a).cast<double>().norm() / n;
  double cost = 0.0;
  for (int i = 1; i <= n; ++i) {
    const int x =
        static_cast<int>(std::lround(a.x() + (b.x() - a.x()) * static_cast<double>(i) / n));
    const int y =
        static_cast<int>(std::lround(a.y() + (b.y() - a.y()) * static_cast<double>(i) / n));
    if (!Traversable(g, x, y, o)) return kInf;
    cost += length * EnterCost(g, x, y, o);
  }
  return cost;
}

}  // namespace

double YawOfHeading(double heading) { return core::NormalizeAngle(heading - M_PI / 2); }
double HeadingOfYaw(double yaw) { return core::NormalizeAngle(yaw + M_PI / 2); }

double StepCost(const core::CostGrid& g, const Eigen::Vector2i& from, const Eigen::Vector2i& to,
                const GlobalPlannerOptions& o) {
  if (!Traversable(g, to.x(), to.y(), o)) return kInf;
  const double length = (from.x() != to.x() && from.y() != to.y()) ? M_SQRT2 : 1.0;
  return length * EnterCost(g, to.x(), to.y(), o);
}

std::optional<GridPath> PlanCells(const core::CostGrid& g, const Eigen::Vector2i& start,
                                  const Eigen::Vector2i& goal, const GlobalPlannerOptions& o) {
  // The start cell is where the machine is: like ROS global_planner (which clears the robot's
  // cell) it is left whatever its cost; the goal must be reachable.
  if (!g.Contains(start.x(), start.y()) || !Traversable(g, goal.x(), goal.y(), o)) {
    return std::nullopt;
  }
  // A border of blocked cells round the grid spares bounds checks in the inner loop.
  const int w = g.width() + 2, h = g.height() + 2;
  const std::size_t size = static_cast<std::size_t>(w) * h;
  std::vector<float> enter(size, -1.0f);  // EnterCost of each cell; < 0 blocked
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x) {
      if (Traversable(g, x, y, o)) {
        enter[static_cast<std::size_t>(y + 1) * w + x + 1] =
            static_cast<float>(EnterCost(g, x, y, o));
      }
    }
  }
  std::vector<double> dist(size, kInf);
  std::vector<std::int32_t> parent(size, -1);
  std::vector<std::uint8_t> done(size, 0);
  const auto index = [w](int x, int y) { return static_cast<std::int32_t>((y + 1) * w + x + 1); };
  const std::int32_t s = index(start.x(), start.y()), target = index(goal.x(), goal.y());
  const int gx = goal.x() + 1, gy = goal.y() + 1;
  auto heuristic = [&](std::int32_t i) {
    return o.astar ? o.neutral_cost * std::hypot(gx - i % w, gy - i / w) : 0.0;
  };
  const std::int32_t offset[8] = {1, -1, w, -w, w + 1, -w + 1, w - 1, -w - 1};
  const double length[8] = {1, 1, 1, 1, M_SQRT2, M_SQRT2, M_SQRT2, M_SQRT2};
  // Relaxes the 8 neighbours of the settled cell i (distance di); `push(j, d)` queues a
  // neighbour whose distance improved.
  auto relax = [&](std::int32_t i, double di, auto&& push) {
    for (int k = 0; k < 8; ++k) {
      const std::int32_t j = i + offset[k];
      const double e = enter[static_cast<std::size_t>(j)];
      if (e < 0.0 || done[static_cast<std::size_t>(j)]) continue;
      const double d = di + length[k] * e;
      if (d < dist[static_cast<std::size_t>(j)]) {
        dist[static_cast<std::size_t>(j)] = d;
        parent[static_cast<std::size_t>(j)] = i;
        push(j, d);
      }
    }
  };
  GridPath path;
  dist[static_cast<std::size_t>(s)] = 0.0;
  if (!o.astar && o.neutral_cost > 0.0 && o.cost_factor >= 0.0) {
    // Dijkstra with buckets of width w = the cheapest step (neutral cost, one cell): a cell in
    // bucket b has its distance in [b w, (b + 1) w) and a step from it lands at least one bucket
    // later, so every cell of the current bucket is final; the buckets form a ring (exact, O(1)
    // per operation; Dial 1969).
    const double bw = o.neutral_cost;
    const double max_step = M_SQRT2 * (o.neutral_cost + o.cost_factor * kUnknown);
    const std::size_t ring = static_cast<std::size_t>(std::ceil(max_step / bw)) + 2;
    const double inv_bw = 1.0 / bw;
    std::vector<std::vector<std::int32_t>> buckets(ring);
    buckets[0].push_back(s);
    std::size_t pending = 1;
    bool reached = false;
    for (std::size_t b = 0; pending > 0 && !reached; ++b) {
      std::vector<std::int32_t>& bucket = buckets[b % ring];
      for (std::size_t q = 0; q < bucket.size(); ++q) {
        const std::int32_t i = bucket[q];
        --pending;
        const double di = dist[static_cast<std::size_t>(i)];
        // Stale entries: the cell moved to an earlier bucket since, or is settled.
        if (done[static_cast<std::size_t>(i)] || static_cast<std::size_t>(di * inv_bw) != b)
          continue;
        done[static_cast<std::size_t>(i)] = 1;
        ++path.expanded;
        if (i == target) reached = true;
        relax(i, di, [&](std::int32_t j, double d) {
          buckets[static_cast<std::size_t>(d * inv_bw) % ring].push_back(j);
          ++pending;
        });
      }
      bucket.clear();
    }
  } else {
    // A*: a binary heap on g + h.
    using Entry = std::pair<double, std::int32_t>;  // priority, cell index
    std::vector<Entry> storage;
    storage.reserve(1 << 16);
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open(std::greater<Entry>(),
                                                                             std::move(storage));
    open.push({heuristic(s), s});
    while (!open.empty()) {
      const std::int32_t i = open.top().second;
      open.pop();
      if (done[static_cast<std::size_t>(i)]) continue;
      done[static_cast<std::size_t>(i)] = 1;
      ++path.expanded;
      if (i == target) break;
      const double di = dist[static_cast<std::size_t>(i)];
      relax(i, di, [&](std::int32_t j, double dj) { open.push({dj + heuristic(j), j}); });
    }
  }
  if (dist[static_cast<std::size_t>(target)] == kInf) return std::nullopt;
  path.cost = dist[static_cast<std::size_t>(target)];
  for (std::int32_t i = target; i >= 0; i = parent[static_cast<std::size_t>(i)]) {
    path.cells.emplace_back(i % w - 1, i / w - 1);
  }
  std::reverse(path.cells.begin(), path.cells.end());
  return path;
}

std::vector<Eigen::Vector3d> PathPoses(const core::CostGrid& g, const GridPath& path,
                                       const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                                       const GlobalPlannerOptions& o, double spacing) {
  std::vector<Eigen::Vector2i> keep;
  if (o.smooth && path.cells.size() > 2) {
    // Greedy shortcut: from each kept cell, the farthest later cell whose straight segment costs
    // no more than the cell path between them.
    std::vector<double> prefix(path.cells.size(), 0.0);
    for (std::size_t i = 1; i < path.cells.size(); ++i) {
      prefix[i] = prefix[i - 1] + StepCost(g, path.cells[i - 1], path.cells[i], o);
    }
    std::size_t i = 0;
    keep.push_back(path.cells[0]);
    while (i + 1 < path.cells.size()) {
      std::size_t best = i + 1;
      for (std::size_t j = std::min(path.cells.size() - 1, i + 400); j > i + 1; --j) {
        if (SegmentCost(g, path.cells[i], path.cells[j], o) <=
            (prefix[j] - prefix[i]) * 1.0 + 1e-9) {
          best = j;
          break;
        }
      }
      keep.push_back(path.cells[best]);
      i = best;
    }
  } else {
    keep = path.cells;
  }
  std::vector<Eigen::Vector2d> points;
  points.push_back(start.head<2>());
  for (std::size_t i = 1; i + 1 < keep.size(); ++i)
    points.push_back(g.CenterOf(keep[i].x(), keep[i].y()));
  points.push_back(goal.head<2>());
  std::vector<Eigen::Vector3d> poses;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const Eigen::Vector2d a = points[i], b = points[i + 1];
    const double len = (b - a).norm();
    const double yaw = len > 1e-9 ? YawOfHeading(std::atan2(b.y() - a.y(), b.x() - a.x()))
                                  : (poses.empty() ? start.z() : poses.back().z());
    const int n = std::max(1, static_cast<int>(std::ceil(len / spacing)));
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(k) / n);
      poses.emplace_back(p.x(), p.y(), poses.empty() ? start.z() : yaw);
    }
  }
  poses.push_back(goal);
  return poses;
}

}  // namespace headway::navigation
