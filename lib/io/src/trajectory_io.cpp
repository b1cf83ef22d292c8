#include "headway/io/trajectory_io.hpp"

#include <fmt/printf.h>

#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>

#include "headway/io/atomic_file.hpp"
#include "headway/io/error.hpp"
#include "text_reader.hpp"

namespace headway::io {

core::Trajectory ReadTumTrajectory(const std::filesystem::path& file) {
  core::Trajectory trajectory;
  std::set<double> seen;
  for (const auto& line : internal::ReadTokenizedLines(file)) {
    internal::LineParser p(file, line);
    p.ExpectCount(8, "timestamp tx ty tz qx qy qz qw");
    double v[8];
    for (int i = 0; i < 8; ++i) v[i] = p.Double(i);
    const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    if (q.norm() < 1e-9) p.Fail("zero quaternion");
    // Finite but absurd (1e300 makes every error infinite): no pose lies 10,000 km away.
    for (int i = 1; i <= 3; ++i) {
      if (std::abs(v[i]) > 1e7) p.Fail("a position beyond 1e7 m (10,000 km) is not a pose");
    }
    if (!seen.insert(v[0]).second) p.Fail("timestamp repeats an earlier line");
    trajectory.Add(v[0], core::Pose3(q, Eigen::Vector3d(v[1], v[2], v[3])));
  }
  trajectory.SortByStamp();
  return trajectory;
}

void WriteTumTrajectory(const std::filesystem::path& file, const core::Trajectory& trajectory) {
  WriteAtomically(file, [&](std::ostream& out) {
    out << "# timestamp tx ty tz qx qy qz qw\n";
    std::string buf;
    for (const auto& p : trajectory) {
      const auto& t = p.pose.translation();
      const auto& q = p.pose.rotation();
      if (!std::isfinite(p.stamp) || !t.allFinite() || !q.coeffs().allFinite()) {
        throw std::runtime_error("refusing to write " + file.string() +
                                 ": a non-finite pose at stamp " + std::to_string(p.stamp));
      }
      buf = fmt::sprintf("%.6f %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", p.stamp, t.x(), t.y(), t.z(),
                         q.x(), q.y(), q.z(), q.w());
      out << buf;
    }
  });
}

std::vector<KeyframeEntry> ReadKeyframes(const std::filesystem::path& file) {
  std::vector<KeyframeEntry> keyframes;
  for (const auto& line : internal::ReadTokenizedLines(file)) {
    internal::LineParser p(file, line);
    p.ExpectCount(2, "frame_index timestamp");
    const long long index = p.Int(0);
    if (index < 0) p.Fail("negative frame index");
    if (!keyframes.empty() && static_cast<std::size_t>(index) <= keyframes.back().frame) {
      p.Fail("frame indices must increase");
    }
    keyframes.push_back({static_cast<std::size_t>(index), p.Double(1)});
  }
  return keyframes;
}

void WriteKeyframes(const std::filesystem::path& file,
                    const std::vector<KeyframeEntry>& keyframes) {
  WriteAtomically(file, [&](std::ostream& out) {
    out << "# frame_index timestamp\n";
    std::string buf;
    for (const auto& k : keyframes) {
      buf = fmt::sprintf("%zu %.6f\n", k.frame, k.stamp);
      out << buf;
    }
  });
}

namespace {

Eigen::Vector3d RollPitchYaw(const Eigen::Matrix3d& R) {
  const double pitch = std::asin(std::max(-1.0, std::min(1.0, -R(2, 0))));
  return {std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0))};
}

}  // namespace

std::vector<core::Relation> ReadRelations(const std::filesystem::path& file) {
  std::vector<core::Relation> relations;
  for (const auto& line : internal::ReadTokenizedLines(file)) {
    internal::LineParser p(file, line);
    p.ExpectCount(8, "t1 t2 x y z roll pitch yaw");
    double v[8];
    for (int i = 0; i < 8; ++i) v[i] = p.Double(i);
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(v[7], Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(v[6], Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(v[5], Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    relations.push_back({v[0], v[1], core::Pose3(R, Eigen::Vector3d(v[2], v[3], v[4]))});
  }
  return relations;
}

void WriteRelations(const std::filesystem::path& file,
                    const std::vector<core::Relation>& relations) {
  WriteAtomically(file, [&](std::ostream& out) {
    out << "# t1 t2 x y z roll pitch yaw (pose at t2 in the frame of the pose at t1)\n";
    std::string buf;
    for (const auto& r : relations) {
      const auto& t = r.T_1_2.translation();
      const Eigen::Vector3d rpy = RollPitchYaw(r.T_1_2.RotationMatrix());
      buf = fmt::sprintf("%.6f %.6f %.9f %.9f %.9f %.9f %.9f %.9f\n", r.t1, r.t2, t.x(), t.y(),
                         t.z(), rpy.x(), rpy.y(), rpy.z());
      out << buf;
    }
  });
}

}  // namespace headway::io
