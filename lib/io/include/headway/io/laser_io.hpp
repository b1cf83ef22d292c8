#pragma once
// Laser logs: CARMEN logs (FLASER, ROBOTLASER1, ODOM; plain or gzip) and Headway's laser.txt.

#include <filesystem>
#include <string>
#include <vector>

#include "headway/core/scan.hpp"

namespace headway::io {

struct StampedPose2 {
  double stamp = 0.0;  // seconds
  core::Pose2 pose;
};

struct LaserLog {
  std::vector<core::LaserScan> scans;  // in file order
  std::vector<StampedPose2> odometry;  // ODOM lines, in file order
  // True when the log's stamps were not strictly increasing and the scans were numbered instead
  // (t = 0.2 s x index); `note` then says so.
  bool renumbered = false;
  std::string note;
};

struct CarmenOptions {
  double max_range = 81.9;       // metres; readings >= this are no return (CARMEN's 81.91)
  double renumber_period = 0.2;  // seconds between numbered scans when stamps are broken
};

// FLASER beams span 180 degrees from -90 (right) counter-clockwise: step pi/n for an even count,
// pi/(n - 1) for an odd one (181, 361). A scan's `pose` holds the log's (corrected) pose fields and
// `odometry` its odometry fields. Throws DataError naming the line on malformed laser or
// odometry lines; other message types (PARAM, NEFF, SYNC, ...) are skipped.
LaserLog ReadCarmenLog(const std::filesystem::path& file, const CarmenOptions& options = {});

// Writes scans as a CARMEN log of ROBOTLASER1 lines (any field of view; plain text, atomically):
// the laser pose fields hold `pose` and the robot pose fields `odometry` (each 0 0 0 where a scan
// has none), as ReadCarmenLog reads them back. Readings >= range_max are written as range_max
// (no return), readings below range_min as 0 (no reading).
void WriteCarmenLog(const std::filesystem::path& file, const std::vector<core::LaserScan>& scans);

// laser.txt: `timestamp angle_min angle_increment range_min range_max n r_1 ... r_n` a line.
std::vector<core::LaserScan> ReadLaserTxt(const std::filesystem::path& file);
void WriteLaserTxt(const std::filesystem::path& file, const std::vector<core::LaserScan>& scans);

// A laser input of either kind: laser.txt (or a sequence folder holding one) or a CARMEN log.
LaserLog ReadLaserInput(const std::filesystem::path& path, const CarmenOptions& options = {});

}  // namespace headway::io
