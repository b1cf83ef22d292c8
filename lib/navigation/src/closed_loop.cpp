#include "headway/navigation/closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "headway/core/options.hpp"

namespace headway::navigation {
namespace {

// One obstacle of the simulation: present or not, where, and how it moves.
struct Agent {
  const core::Obstacle* spec;
  bool present = false, gone = false, deferred = false;
  Eigen::Vector2d position;
};

// An obstacle present now as a list entry MarkObstacles and ObstacleOutline accept: appears at
// 0 at its current position, moving on at its velocity.
core::Obstacle Snapshot(const Agent& a) {
  core::Obstacle ob = *a.spec;
  ob.position = a.position;
  ob.appear = 0.0;
  ob.vanish = 1e300;
  return ob;
}

// The obstacles of the simulation as the machine meets them: each appears on its schedule
// (where there is room for it), vanishes, and moves on at its velocity unless that brings it
// nearer the machine than the standoff.
class ObstacleWorld {
 public:
  ObstacleWorld(const std::vector<core::Obstacle>& obstacles, const Polygon& footprint,
                const core::CostGrid& static_layer, const LocalPlannerOptions& o)
      : fp_(footprint), static_layer_(static_layer), o_(o) {
    for (const auto& ob : obstacles) agents_.push_back({&ob, false, false, false, ob.position});
  }

  // The scene at time t with the machine at `machine` moving at v. An obstacle comes into view
  // no nearer than the machine, at its speed v, can stop short of it with min_clearance to
  // spare: standoff + v^2 / (2 a) + min_clearance. `deferred` counts the obstacles kept back.
  void Update(double t, const Eigen::Vector3d& machine, double v, int* deferred) {
    const double appear_distance =
        o_.agent_standoff + v * v / (2.0 * o_.max_acceleration) + o_.min_clearance;
    for (auto& a : agents_) {
      if (a.gone) continue;
      if (t >= a.spec->vanish) {
        a.present = false, a.gone = true;
        continue;
      }
      if (!a.present) {
        if (t < a.spec->appear) continue;
        // Where the schedule puts it now (it has been moving since `appear`).
        const Eigen::Vector2d at = a.spec->position + a.spec->velocity * (t - a.spec->appear);
        if (DistanceTo(*a.spec, at, machine) < appear_distance) {
          if (!a.deferred) a.deferred = true, ++*deferred;
          continue;
        }
        a.present = true, a.position = at;
        continue;
      }
      if (a.spec->velocity.squaredNorm() == 0.0) continue;
      const Eigen::Vector2d next = a.position + a.spec->velocity * o_.control_period;
      if (DistanceTo(*a.spec, next, machine) >= o_.agent_standoff) a.position = next;
    }
  }

  // The outlines of the obstacles present, `ahead` seconds on at their velocity.
  std::vector<Polygon> Outlines(double ahead) const {
    std::vector<Polygon> out;
    for (const auto& a : agents_) {
      if (a.present) out.push_back(ObstacleOutline(Snapshot(a), ahead));
    }
    return out;
  }

  // The obstacles present, as a list that appears at 0 where they are now.
  std::vector<core::Obstacle> Present() const {
    std::vector<core::Obstacle> now;
    for (const auto& a : agents_) {
      if (a.present) now.push_back(Snapshot(a));
    }
    return now;
  }

  std::vector<bool> PresentFlags() const {
    std::vector<bool> flags;
    for (const auto& a : agents_) flags.push_back(a.present);
    return flags;
  }

  // Clearance over the static layer with the present obstacles `ahead` seconds on.
  ClearanceField FieldAhead(double ahead) const {
    core::CostGrid g = static_layer_;
    MarkObstacles(Present(), ahead, g);
    return ClearanceField(g);
  }

  std::size_t size() const { return agents_.size(); }

 private:
  double DistanceTo(const core::Obstacle& ob, const Eigen::Vector2d& at,
                    const Eigen::Vector3d& machine) const {
    core::Obstacle probe = ob;
    probe.position = at, probe.appear = 0.0, probe.vanish = 1e300;
    return PolygonDistance(FootprintAt(fp_, machine), ObstacleOutline(probe, 0.0));
  }

  const Polygon& fp_;
  const core::CostGrid& static_layer_;
  const LocalPlannerOptions& o_;
  std::vector<Agent> agents_;
};

}  // namespace

const char* OutcomeName(LocalOutcome outcome) {
  return outcome == LocalOutcome::kReached ? "reached" : "blocked";
}

LocalRunStats Stats(const LocalRun& run, double T) {
  LocalRunStats st;
  if (run.steps.empty()) return st;
  st.min_clearance = 1e300;
  for (std::size_t i = 0; i < run.steps.size(); ++i) {
    const LocalStep& s = run.steps[i];
    st.min_clearance = std::min(st.min_clearance, s.clearance);
    st.max_velocity = std::max(st.max_velocity, std::abs(s.v));
    st.max_angular_velocity = std::max(st.max_angular_velocity, std::abs(s.omega));
    if (i > 0)
      st.max_acceleration = std::max(st.max_acceleration, std::abs(s.v - run.steps[i - 1].v) / T);
    st.band_ms_mean += s.band_ms;
    st.band_ms_max = std::max(st.band_ms_max, s.band_ms);
  }
  st.band_ms_mean /= static_cast<double>(run.steps.size());
  st.seconds = run.steps.back().t;
  return st;
}

LocalRun RunLocalPlanner(const core::OccupancyGrid& map,
                         const std::vector<core::Obstacle>& obstacles,
                         const std::vector<Eigen::Vector3d>& path, const CostmapOptions& cm,
                         const LocalPlannerOptions& o, const GlobalPlannerOptions& global) {
  core::RequireValid(o);
  LocalRun run;
  if (path.size() < 2) return run;
  const auto& fp = cm.footprint;
  const Eigen::Vector3d goal = path.back();
  const double T = o.control_period;
  const core::CostGrid static_layer = StaticLayer(map, cm);
  const CollisionChecker checker(static_layer, fp);
  LocalPlanner planner(path, fp, o);

  ObstacleWorld world(obstacles, fp, static_layer, o);

  Eigen::Vector3d pose = path.front();  // x, y, yaw
  double v = 0.0, w = 0.0;
  double best_to_goal = 1e18, best_time = 0.0, last_replan = 0.0;
  double t = 0.0;
  std::vector<bool> present_before(world.size(), false);
  double backup_left = 0.0, last_backup = -1e9;
  // Past max_time only to brake to rest (at most max_velocity / max_acceleration seconds).
  const double t_end = o.max_time + o.max_velocity / o.max_acceleration +
                       o.max_angular_velocity / o.max_angular_acceleration + T;
  for (int tick = 0; t <= t_end; ++tick, t = tick * T) {
    world.Update(t, pose, v, &run.deferred_obstacles);
    const std::vector<Polygon> now = world.Outlines(0.0);
    LocalStep step;
    step.t = t;
    step.pose = pose;
    step.v = v;
    step.omega = w;
    step.clearance = checker.Clearance(pose, now);
    run.obstacle_outlines.push_back(now);
    const double to_goal = (goal.head<2>() - pose.head<2>()).norm();
    if (to_goal < best_to_goal - 0.05) best_to_goal = to_goal, best_time = t;
    const bool stopped = std::abs(v) < 1e-9 && std::abs(w) < 1e-9;
    // Arrived, or no progress for stall_time: brake to a stop within the limits (each braking
    // step gated as any other), then end the run.
    const bool arrived = run.reached || to_goal < o.goal_tolerance;
    const bool giving_up = !arrived && (t - best_time > o.stall_time || t >= o.max_time);
    if (arrived || giving_up) {
      run.reached = arrived;
      run.steps.push_back(step);
      if (stopped) {
        if (giving_up) run.blocked_time = t, run.blocked_pose = pose;
        break;
      }
      const auto [vb, wb] = planner.Brake(v, w);
      const Eigen::Vector3d next = planner.Advance(pose, vb, wb);
      if (checker.SweptClearance(pose, next, now) < 0.0 ||
          checker.SweptClearance(pose, next, world.Outlines(T)) < 0.0) {
        ++run.emergency_stops;
        v = w = 0.0;
        continue;
      }
      pose = next, v = vb, w = wb;
      continue;
    }
    // Plan the global path again around what is there now: when an obstacle came into view or
    // left it, and when stopped without progress (a moving obstacle may have opened a way).
    const std::vector<bool> present_now = world.PresentFlags();
    const bool scene_changed = present_now != present_before;
    present_before = present_now;
    const double stuck_for = t - best_time;
    if (scene_changed || (stuck_for >= o.replan_wait && t - last_replan >= o.replan_wait)) {
      last_replan = t;
      const core::CostGrid costs = BuildCostmap(map, world.Present(), 0.0, cm);
      const auto s = costs.CellOf(pose.head<2>()), g = costs.CellOf(goal.head<2>());
      if (s && g) {
        if (const auto cells = PlanCells(costs, *s, *g, global)) {
          planner.SetGlobalPath(PathPoses(costs, *cells, pose, goal, global));
          ++run.replans;
        }
      }
    }
    // The executor: a step's swept footprint must not overlap a lethal cell or an obstacle,
    // present now or where it will be at the period's end; else brake, else stop in place.
    const std::vector<Polygon> ahead = world.Outlines(T);
    auto clear = [&](double vv, double ww, Eigen::Vector3d* next) {
      *next = planner.Advance(pose, vv, ww);
      return checker.SweptClearance(pose, *next, now) >= 0.0 &&
             checker.SweptClearance(pose, *next, ahead) >= 0.0;
    };
    Eigen::Vector3d next;
    // Recovery (nav2's back-up behaviour): no progress for two replan waits and the band still
    // finds no way: reverse straight for backup_distance, then plan again from there.
    if (backup_left <= 0.0 && stuck_for >= 2.0 * o.replan_wait &&
        t - last_backup >= 4.0 * o.replan_wait) {
      backup_left = o.backup_distance, last_backup = t;
      ++run.backups;
    }
    if (backup_left > 0.0) {
      run.steps.push_back(step);
      const auto [vr, wr] = planner.Toward(-o.max_velocity_backwards, 0.0, v, w);
      // Backing keeps min_clearance (or what is left of it) with room to brake from its speed
      // (v^2 / 2a): it must not end against the rock.
      const bool keeps = clear(vr, wr, &next) && checker.Clearance(next, ahead) >=
                                                     std::min(o.min_clearance, step.clearance) +
                                                         vr * vr / (2.0 * o.max_acceleration);
      if (keeps) {
        pose = next, v = vr, w = wr;
        backup_left -= std::abs(vr) * T;
        if (backup_left <= 0.0) last_replan = -1e9;  // plan again at once
      } else {
        backup_left = 0.0;
        const auto [vb, wb] = planner.Brake(v, w);
        if (clear(vb, wb, &next))
          pose = next, v = vb, w = wb;
        else
          v = w = 0.0, ++run.emergency_stops;
      }
      continue;
    }
    const ClearanceField next_field = world.FieldAhead(T);
    const LocalPlanner::Command cmd = planner.Plan(pose, v, w, next_field);
    step.band_ms = cmd.band_ms;
    run.steps.push_back(step);
    if (clear(cmd.v, cmd.omega, &next)) {
      pose = next, v = cmd.v, w = cmd.omega;
      continue;
    }
    ++run.vetoed_steps;
    const auto [vb, wb] = planner.Brake(v, w);
    if (clear(vb, wb, &next)) {
      pose = next, v = vb, w = wb;
    } else {
      ++run.emergency_stops;
      v = w = 0.0;
    }
  }
  if (!run.reached && run.blocked_time == 0.0) {
    run.blocked_time = run.steps.empty() ? 0.0 : run.steps.back().t;
    run.blocked_pose = pose;
  }
  run.outcome = run.reached ? LocalOutcome::kReached : LocalOutcome::kBlocked;
  for (const auto& p : planner.band().poses)
    run.last_band.emplace_back(p.x(), p.y(), YawOfHeading(p.z()));
  return run;
}

}  // namespace headway::navigation
