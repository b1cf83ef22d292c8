#pragma once
// Stamps in seconds to ros::Time and back, exact to the microsecond of the sequences' 6-decimal
// stamps (a double holds a 10-digit second with its microseconds to about 0.1 us).

#include <ros/time.h>

#include <cmath>
#include <cstdint>

namespace headway::rosbag1::internal {

inline ros::Time ToTime(double seconds) {
  const double whole = std::floor(seconds);
  auto nsec = static_cast<std::int64_t>(std::llround((seconds - whole) * 1e9));
  auto sec = static_cast<std::int64_t>(whole);
  if (nsec >= 1000000000) sec += 1, nsec -= 1000000000;
  if (sec < 0) sec = 0, nsec = 0;  // ROS 1 time starts at 1970
  return ros::Time(static_cast<std::uint32_t>(sec), static_cast<std::uint32_t>(nsec));
}

inline double Seconds(const ros::Time& t) { return t.sec + 1e-9 * t.nsec; }

}  // namespace headway::rosbag1::internal
