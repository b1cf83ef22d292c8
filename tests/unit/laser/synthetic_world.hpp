#pragma once
// Synthetic laser worlds for the laser tests: line segments, a 2D laser cast into them (361
// beams over 180 degrees, 30 m range, Gaussian range noise in metres), and paths through them.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "headway/core/pose.hpp"
#include "headway/core/scan.hpp"

namespace headway::laser::synthetic {

struct Segment {
  Eigen::Vector2d a, b;
};

// A 20 m x 12 m hall with an inner block and some pillars: a loop around the block.
inline std::vector<Segment> World() {
  std::vector<Segment> w;
  auto box = [&](double x0, double y0, double x1, double y1) {
    w.push_back({{x0, y0}, {x1, y0}});
    w.push_back({{x1, y0}, {x1, y1}});
    w.push_back({{x1, y1}, {x0, y1}});
    w.push_back({{x0, y1}, {x0, y0}});
  };
  box(-10, -6, 10, 6);
  box(-6, -2.5, 6, 2.5);
  box(-8.5, 4, -8, 4.5);
  box(3, -5, 3.6, -4.4);
  box(8, 1, 8.4, 1.2);
  w.push_back({{-2, 2.5}, {-2, 3.5}});
  w.push_back({{1, -2.5}, {1.5, -3.2}});
  return w;
}

inline core::LaserScan CastScan(const std::vector<Segment>& world, const core::Pose2& pose,
                                double noise, std::mt19937& rng, double stamp) {
  core::LaserScan s;
  s.stamp = stamp;
  s.angle_min = -M_PI / 2;
  s.angle_increment = M_PI / 360;
  s.range_min = 0.05;
  s.range_max = 30.0;
  std::normal_distribution<double> g(0.0, noise);
  for (int i = 0; i <= 360; ++i) {
    const double a = pose.theta() + s.angle_min + i * s.angle_increment;
    const Eigen::Vector2d d(std::cos(a), std::sin(a)), o = pose.translation();
    double best = s.range_max;
    for (const auto& seg : world) {
      const Eigen::Vector2d e = seg.b - seg.a;
      const double den = d.x() * e.y() - d.y() * e.x();
      if (std::abs(den) < 1e-12) continue;
      const Eigen::Vector2d w = seg.a - o;
      const double t = (w.x() * e.y() - w.y() * e.x()) / den;
      const double u = (w.x() * d.y() - w.y() * d.x()) / den;
      if (t > 0 && u >= 0 && u <= 1) best = std::min(best, t);
    }
    s.ranges.push_back(static_cast<float>(best < s.range_max ? best + g(rng) : s.range_max));
  }
  return s;
}

// Laps around the inner block, 0.1 m apart, counter-clockwise.
inline std::vector<core::Pose2> Path(int laps) {
  std::vector<Eigen::Vector2d> corners{{-8, -4.2}, {8, -4.2}, {8, 4.2}, {-8, 4.2}};
  std::vector<core::Pose2> path;
  for (int lap = 0; lap < laps; ++lap) {
    for (int c = 0; c < 4; ++c) {
      const Eigen::Vector2d a = corners[c], b = corners[(c + 1) % 4];
      const double heading = std::atan2(b.y() - a.y(), b.x() - a.x());
      const int steps = static_cast<int>((b - a).norm() / 0.1);
      for (int k = 0; k < steps; ++k) {
        path.emplace_back(a.x() + (b - a).x() * k / steps, a.y() + (b - a).y() * k / steps,
                          heading);
      }
    }
  }
  return path;
}

// A straight corridor `width` metres wide from x = 0 to x = `length` (both ends closed), with no
// other feature: inside it a scan fixes y and the heading, and x only where an end is in range.
inline std::vector<Segment> Corridor(double length, double width) {
  const double h = width / 2;
  return {{{0, -h}, {length, -h}},
          {{0, h}, {length, h}},
          {{0, -h}, {0, h}},
          {{length, -h}, {length, h}}};
}

}  // namespace headway::laser::synthetic
