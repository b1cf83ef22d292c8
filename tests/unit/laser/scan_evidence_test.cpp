// What a scan's own geometry pins (scan_evidence.hpp), and front_end.fuse: auto, which fuses the
// match with the odometry where most scans pin some direction by less than one return's worth.

#include "../../../lib/laser/src/scan_evidence.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "headway/laser/odometry_noise.hpp"
#include "headway/laser/slam.hpp"
#include "synthetic_world.hpp"

namespace headway::laser {
namespace {

using synthetic::CastScan;
using synthetic::Corridor;

std::vector<core::LaserScan> Cast(const std::vector<synthetic::Segment>& world,
                                  const std::vector<core::Pose2>& path, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<core::LaserScan> scans;
  for (std::size_t k = 0; k < path.size(); ++k) {
    scans.push_back(CastScan(world, path[k], 0.01, rng, 0.1 * static_cast<double>(k)));
  }
  return scans;
}

// 4 m wide, 200 m long, driven along its middle from x = 20: the ends lie beyond the 30 m the
// matcher uses, so only the walls (and a few tilted normals among them) are in view.
std::vector<core::Pose2> CorridorPath(double from, int steps) {
  std::vector<core::Pose2> path;
  for (int k = 0; k < steps; ++k) path.emplace_back(from + 0.1 * k, 0.3, 0.0);
  return path;
}

TEST(ScanEvidence, ACorridorScanPinsItsLengthByLessThanOneReturn) {
  SlamOptions o;
  const auto corridor = Cast(Corridor(200.0, 4.0), CorridorPath(20.0, 50), 1);
  const internal::GeometryCensus in_corridor = internal::CountDegenerateScans(corridor, o);
  EXPECT_EQ(in_corridor.scans, 50u);
  EXPECT_EQ(in_corridor.degenerate, 50u);
  // 10 m before the end wall, facing it: its returns pin the position along the corridor.
  const auto facing_end = Cast(Corridor(200.0, 4.0), CorridorPath(185.0, 50), 2);
  EXPECT_EQ(internal::CountDegenerateScans(facing_end, o).degenerate, 0u);
  // The hall with its block and pillars: walls in every direction.
  const auto hall = Cast(synthetic::World(), synthetic::Path(1), 3);
  const internal::GeometryCensus in_hall = internal::CountDegenerateScans(hall, o);
  EXPECT_LT(in_hall.degenerate, in_hall.scans / 4) << in_hall.degenerate << " of " << in_hall.scans;
}

TEST(ScanEvidence, WeakestDirectionCountsNormalsAsAtMostEffectivePoints) {
  // 100 returns on walls along x (normals along y) and 10 on a wall across (normals along x):
  // 10 of 110 returns pin x, counted as 30 effective returns: 30 * 10 / 110.
  std::vector<Eigen::Vector2d> normals(100, Eigen::Vector2d(0, 1));
  normals.insert(normals.end(), 10, Eigen::Vector2d(1, 0));
  normals.insert(normals.end(), 5, Eigen::Vector2d::Zero());  // no normal: not counted
  EXPECT_NEAR(internal::WeakestDirectionReturns(normals, 30.0), 30.0 * 10 / 110, 1e-12);
  // Fewer returns than effective_points count one each.
  const std::vector<Eigen::Vector2d> few{{1, 0}, {0, 1}, {0, 1}};
  EXPECT_NEAR(internal::WeakestDirectionReturns(few, 30.0), 1.0, 1e-12);
  EXPECT_EQ(internal::WeakestDirectionReturns({}, 30.0), 0.0);
}

TEST(ScanEvidence, AutoFusesInACorridorWithOdometryOnly) {
  const auto path = CorridorPath(20.0, 120);
  const auto scans = Cast(Corridor(200.0, 4.0), path, 4);
  OdometryNoise noise;
  noise.seed = 5;
  const auto odom = NoisyOdometry(path, noise);
  SlamOptions o;
  ASSERT_EQ(o.front_end.fuse, "auto");
  o.refine.enabled = false;
  const SlamResult with_odometry = RunLaserSlam(scans, &odom, o);
  EXPECT_TRUE(with_odometry.stats.fused);
  EXPECT_EQ(with_odometry.stats.scans_degenerate_geometry, scans.size());
  EXPECT_GT(with_odometry.stats.scans_degenerate, scans.size() / 2);
  // The same as asking for it.
  SlamOptions on = o;
  on.front_end.fuse = "true";
  const SlamResult forced = RunLaserSlam(scans, &odom, on);
  ASSERT_EQ(forced.poses.size(), with_odometry.poses.size());
  for (std::size_t k = 0; k < scans.size(); ++k) {
    EXPECT_EQ(forced.poses[k].translation(), with_odometry.poses[k].translation());
  }
  // Without odometry nothing would hold the corridor's length: the plain front end.
  EXPECT_FALSE(RunLaserSlam(scans, nullptr, o).stats.fused);
  // Off when asked, and counted only for auto.
  SlamOptions off = o;
  off.front_end.fuse = "false";
  const SlamResult plain = RunLaserSlam(scans, &odom, off);
  EXPECT_FALSE(plain.stats.fused);
  EXPECT_EQ(plain.stats.scans_degenerate_geometry, static_cast<std::size_t>(-1));
  EXPECT_EQ(plain.stats.scans_degenerate, 0u);
  // A share of 1: fused only where every scan is degenerate, as here.
  SlamOptions strict = o;
  strict.front_end.fuse_auto_share = 1.0;
  EXPECT_TRUE(RunLaserSlam(scans, &odom, strict).stats.fused);
  SlamOptions bad = o;
  bad.front_end.fuse = "yes";
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("front_end.fuse"), std::string::npos) << why;
  bad = o;
  bad.front_end.fuse_auto_share = 0.0;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("fuse_auto_share"), std::string::npos) << why;
}

}  // namespace
}  // namespace headway::laser
