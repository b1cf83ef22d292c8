#include "headway/io/laser_io.hpp"

#include <fmt/printf.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "headway/io/atomic_file.hpp"
#include "headway/io/error.hpp"
#include "text_reader.hpp"

namespace headway::io {
namespace {

std::size_t BeamCount(const internal::LineParser& p, std::size_t field) {
  const long long n = p.Int(field);
  if (n <= 0 || n > 100000) p.Fail("implausible beam count " + std::to_string(n));
  return static_cast<std::size_t>(n);
}

float Range(const internal::LineParser& p, std::size_t field) {
  const double r = p.Double(field, false);
  if (std::isnan(r)) p.Fail("range is NaN");
  return static_cast<float>(r);
}

// After the numeric fields (`numbers` tokens) a CARMEN line ends there or with a host name and a
// logger stamp. More tokens, or a number where the host name goes, mean the line holds more
// readings than its count says: reading on would take ranges for poses and stamps.
void ExpectTail(const internal::LineParser& p, std::size_t numbers, const std::string& what) {
  if (p.size() == numbers) return;
  bool host_is_number = false;
  if (p.size() > numbers) {
    const std::string host = p.Token(numbers);
    char* end = nullptr;
    std::strtod(host.c_str(), &end);
    host_is_number = end != host.c_str() && *end == '\0';
  }
  if (host_is_number) {
    p.Fail(what + " does not match its fields: a number (" + p.Token(numbers) +
           ") where the host name goes, so the line holds more readings than its count");
  }
  if (p.size() != numbers + 2) {
    p.Fail(what + " does not match its fields: " + std::to_string(p.size()) + " tokens, expected " +
           std::to_string(numbers) + " or " + std::to_string(numbers + 2) +
           " (with host and logger stamp)");
  }
}

}  // namespace

LaserLog ReadCarmenLog(const std::filesystem::path& file, const CarmenOptions& options) {
  LaserLog log;
  for (const auto& line : internal::ReadTokenizedLines(file)) {
    internal::LineParser p(file, line);
    const std::string_view tag = line.tokens[0];
    if (tag == "FLASER") {
      p.ExpectAtLeast(2,
                      "FLASER n r_1..r_n x y theta odom_x odom_y odom_theta ipc_t host logger_t");
      const std::size_t n = BeamCount(p, 1);
      p.ExpectAtLeast(2 + n + 7, "FLASER n r_1..r_n x y theta odom_x odom_y odom_theta ipc_t");
      ExpectTail(p, 2 + n + 7, "FLASER: its count of readings");
      core::LaserScan scan;
      scan.ranges.resize(n);
      for (std::size_t i = 0; i < n; ++i) scan.ranges[i] = Range(p, 2 + i);
      const std::size_t k = 2 + n;
      scan.pose = core::Pose2(p.Double(k), p.Double(k + 1), p.Double(k + 2));
      scan.odometry = core::Pose2(p.Double(k + 3), p.Double(k + 4), p.Double(k + 5));
      scan.stamp = p.Double(k + 6);
      scan.angle_min = -M_PI / 2.0;
      scan.angle_increment =
          (n % 2 == 1 && n > 1) ? M_PI / static_cast<double>(n - 1) : M_PI / static_cast<double>(n);
      scan.range_min = 0.0;
      scan.range_max = options.max_range;
      log.scans.push_back(std::move(scan));
    } else if (tag == "ROBOTLASER1") {
      // type start_angle fov resolution max_range accuracy remission_mode n r.. m rem.. laser_x
      // laser_y laser_theta robot_x robot_y robot_theta tv rv fwd side turn ipc_t host logger_t
      p.ExpectAtLeast(9, "ROBOTLASER1 header");
      const std::size_t n = BeamCount(p, 8);
      p.ExpectAtLeast(9 + n + 1, "ROBOTLASER1 ranges and remission count");
      const long long m = p.Int(9 + n);
      if (m < 0 || m > 100000) p.Fail("implausible remission count");
      const std::size_t k = 10 + n + static_cast<std::size_t>(m);
      p.ExpectAtLeast(k + 12, "ROBOTLASER1 poses, velocities and timestamp");
      ExpectTail(p, k + 12, "ROBOTLASER1: its counts of readings and remissions");
      core::LaserScan scan;
      scan.angle_min = p.Double(2);
      scan.angle_increment = p.Double(4);
      scan.range_min = 0.0;
      scan.range_max = std::min(p.Double(5), options.max_range);
      scan.ranges.resize(n);
      for (std::size_t i = 0; i < n; ++i) scan.ranges[i] = Range(p, 9 + i);
      scan.pose = core::Pose2(p.Double(k), p.Double(k + 1), p.Double(k + 2));
      // The laser pose fields go to `pose`, the robot pose fields to `odometry`.
      scan.odometry = core::Pose2(p.Double(k + 3), p.Double(k + 4), p.Double(k + 5));
      scan.stamp = p.Double(k + 11);
      log.scans.push_back(std::move(scan));
    } else if (tag == "ODOM") {
      p.ExpectAtLeast(8, "ODOM x y theta tv rv accel ipc_t");
      log.odometry.push_back({p.Double(7), core::Pose2(p.Double(1), p.Double(2), p.Double(3))});
    }
  }
  if (log.scans.empty()) throw DataError(file, "", "no FLASER or ROBOTLASER1 scans");
  bool increasing = true;
  for (std::size_t i = 1; i < log.scans.size() && increasing; ++i) {
    increasing = log.scans[i].stamp > log.scans[i - 1].stamp;
  }
  if (!increasing) {
    for (std::size_t i = 0; i < log.scans.size(); ++i) {
      log.scans[i].stamp = options.renumber_period * static_cast<double>(i);
    }
    log.renumbered = true;
    log.note = file.filename().string() +
               ": laser stamps are not strictly increasing; scans numbered at " +
               std::to_string(options.renumber_period) + " s";
  }
  return log;
}

std::vector<core::LaserScan> ReadLaserTxt(const std::filesystem::path& file) {
  std::vector<core::LaserScan> scans;
  for (const auto& line : internal::ReadTokenizedLines(file)) {
    internal::LineParser p(file, line);
    p.ExpectAtLeast(6, "timestamp angle_min angle_increment range_min range_max n r_1..r_n");
    const std::size_t n = BeamCount(p, 5);
    p.ExpectCount(6 + n, "timestamp angle_min angle_increment range_min range_max n r_1..r_n");
    core::LaserScan scan;
    scan.stamp = p.Double(0);
    scan.angle_min = p.Double(1);
    scan.angle_increment = p.Double(2);
    if (scan.angle_increment == 0.0 && n > 1) p.Fail("angle_increment is 0: beams at one angle");
    if (std::abs(scan.angle_increment) * static_cast<double>(n > 0 ? n - 1 : 0) > 2.0 * M_PI + 1e-6)
      p.Fail("angle_increment x (n - 1) exceeds a full turn");
    scan.range_min = p.Double(3);
    scan.range_max = p.Double(4);
    if (scan.range_max <= scan.range_min) p.Fail("range_max must exceed range_min");
    scan.ranges.resize(n);
    for (std::size_t i = 0; i < n; ++i) scan.ranges[i] = Range(p, 6 + i);
    if (!scans.empty() && scan.stamp <= scans.back().stamp) p.Fail("timestamps must increase");
    scans.push_back(std::move(scan));
  }
  return scans;
}

void WriteLaserTxt(const std::filesystem::path& file, const std::vector<core::LaserScan>& scans) {
  WriteAtomically(file, [&](std::ostream& out) {
    out << "# timestamp angle_min angle_increment range_min range_max n r_1 ... r_n\n";
    std::string buf;
    for (const auto& s : scans) {
      buf = fmt::sprintf("%.6f %.9g %.9g %.4g %.4g %zu", s.stamp, s.angle_min, s.angle_increment,
                         s.range_min, s.range_max, s.ranges.size());
      out << buf;
      for (float r : s.ranges) {
        buf = fmt::sprintf(" %.4f", static_cast<double>(r));
        out << buf;
      }
      out << '\n';
    }
  });
}

void WriteCarmenLog(const std::filesystem::path& file, const std::vector<core::LaserScan>& scans) {
  WriteAtomically(file, [&](std::ostream& out) {
    out << "# CARMEN log written by headway. ROBOTLASER1 laser_type start_angle field_of_view "
           "angular_resolution maximum_range accuracy remission_mode num_readings [ranges] "
           "num_remissions laser_x laser_y laser_theta robot_x robot_y robot_theta laser_tv "
           "laser_rv forward_safety_dist side_safety_dist turn_axis ipc_timestamp ipc_hostname "
           "logger_timestamp\n";
    std::string buf;
    for (const auto& s : scans) {
      const double fov =
          s.angle_increment * static_cast<double>(s.ranges.empty() ? 0 : s.ranges.size() - 1);
      buf = fmt::sprintf("ROBOTLASER1 0 %.9g %.9g %.9g %.4g 0.01 0 %zu", s.angle_min, fov,
                         s.angle_increment, s.range_max, s.ranges.size());
      out << buf;
      for (float r : s.ranges) {
        // ROBOTLASER1 has no minimum range field: a reading below it is written as 0 (none).
        const double v = r < s.range_min ? 0.0 : std::min(static_cast<double>(r), s.range_max);
        buf = fmt::sprintf(" %.4f", v);
        out << buf;
      }
      const core::Pose2 laser = s.pose.value_or(core::Pose2());
      const core::Pose2 robot = s.odometry.value_or(core::Pose2());
      buf = fmt::sprintf(" 0 %.6f %.6f %.8f %.6f %.6f %.8f 0 0 0 0 0 %.6f headway %.6f\n",
                         laser.x(), laser.y(), laser.theta(), robot.x(), robot.y(), robot.theta(),
                         s.stamp, s.stamp);
      out << buf;
    }
  });
}

LaserLog ReadLaserInput(const std::filesystem::path& path, const CarmenOptions& options) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    const auto txt = path / "laser.txt";
    if (!std::filesystem::exists(txt)) throw DataError(txt, "", "missing");
    LaserLog log;
    log.scans = ReadLaserTxt(txt);
    if (log.scans.empty()) throw DataError(txt, "", "no scans");
    return log;
  }
  if (path.filename() == "laser.txt") {
    LaserLog log;
    log.scans = ReadLaserTxt(path);
    if (log.scans.empty()) throw DataError(path, "", "no scans");
    return log;
  }
  return ReadCarmenLog(path, options);
}

}  // namespace headway::io
