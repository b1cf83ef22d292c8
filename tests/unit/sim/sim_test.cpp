// The simulator against its own contract: sensors consistent with the ground truth and the scene,
// files in the documented formats, determinism for a seed.

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "headway/core/frames.hpp"
#include "headway/io/config.hpp"
#include "headway/io/error.hpp"
#include "headway/io/laser_io.hpp"
#include "headway/io/manifest.hpp"
#include "headway/io/roadway_io.hpp"
#include "headway/io/sequence.hpp"
#include "headway/io/trajectory_io.hpp"
#include "headway/pipeline/simulate.hpp"
#include "headway/sim/motion.hpp"
#include "headway/sim/simulate.hpp"
#include "test_helpers.hpp"

namespace headway::sim {
namespace {

namespace fs = std::filesystem;

// The `small` preset at 2 frames and 2 scans per second: the whole path in ~70 frames.
SimOptions Fast() {
  SimOptions o = Preset("small");
  o.camera.rate = 2.0;
  o.laser.rate = 2.0;
  return o;
}

class Simulated : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir();
    summary_ = pipeline::Simulate(Fast(), dir_->path() / "seq");
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static fs::path Seq() { return dir_->path() / "seq"; }

  static testing::TempDir* dir_;
  static pipeline::SimulationSummary summary_;
};

testing::TempDir* Simulated::dir_ = nullptr;
pipeline::SimulationSummary Simulated::summary_;

TEST_F(Simulated, WritesTheTumLayoutThatHeadwayReads) {
  const io::Sequence seq = io::ReadSequence(Seq());
  EXPECT_EQ(seq.frames.size(), summary_.frames);
  EXPECT_GT(summary_.frames, 60u);
  EXPECT_EQ(seq.camera_source, "camera.yaml");
  EXPECT_DOUBLE_EQ(seq.camera.intrinsics.fx, 517.3);  // freiburg1 by default
  ASSERT_TRUE(seq.groundtruth.has_value());
  EXPECT_EQ(seq.groundtruth->size(), seq.frames.size());
  ASSERT_TRUE(seq.laser.has_value());
  // Map frame = first body frame: the first body pose is the identity, and the first camera
  // pose is the mounting.
  const auto body = io::ReadTumTrajectory(Seq() / "body_groundtruth.txt");
  testing::ExpectPoseNear(body[0].pose, core::Pose3::Identity(), 1e-9, 1e-9);
  testing::ExpectPoseNear((*seq.groundtruth)[0].pose, seq.camera.mounting.T_body_camera, 1e-8,
                          1e-8);
  // It drives ~5 m in and back.
  double furthest = 0.0;
  for (const auto& p : body) furthest = std::max(furthest, p.pose.translation().norm());
  EXPECT_NEAR(furthest, 5.0, 0.3);
  EXPECT_LT(body.poses().back().pose.translation().norm(), 0.05);
  EXPECT_NEAR(summary_.path_length, 10.0, 0.5);
}

TEST_F(Simulated, BodyTruthMatchesTheDesignAndTheTrajectory) {
  const auto rows = io::ReadBodyPoseCsv(Seq() / "body_pose_truth.csv");
  const auto body = io::ReadTumTrajectory(Seq() / "body_groundtruth.txt");
  const auto design = io::ReadRoadwayYaml(Seq() / "roadway.yaml");
  ASSERT_EQ(rows.size(), body.size());
  for (std::size_t k = 0; k < rows.size(); k += 7) {
    const core::BodyAngles a = core::BodyAnglesFromRotation(body[k].pose.RotationMatrix());
    EXPECT_NEAR(rows[k].yaw_deg, a.yaw * 180 / M_PI, 1e-3);
    EXPECT_NEAR(rows[k].pitch_deg, a.pitch * 180 / M_PI, 1e-3);
    EXPECT_NEAR(rows[k].roll_deg, a.roll * 180 / M_PI, 1e-3);
    ASSERT_TRUE(rows[k].deviation.has_value());
    // Weaving stays within 0..2 x 0.1 m to the right, angles within a few degrees.
    EXPECT_GT(rows[k].deviation->lateral, -0.02);
    EXPECT_LT(rows[k].deviation->lateral, 0.22);
    EXPECT_LT(std::abs(rows[k].deviation->heading_error_deg), 5.0);
    EXPECT_LT(std::abs(rows[k].roll_deg), 1.5);
  }
  EXPECT_NEAR(rows[0].deviation->chainage, 6.0, 0.01);  // `behind` of the small preset
  EXPECT_EQ(design.section().width, 4.5);
}

// Pixel rays of the (distorted) image for projecting between frames.
struct CameraGeometry {
  cv::Matx33d K;
  std::vector<double> dist;
};

TEST_F(Simulated, DepthIsConsistentBetweenFramesWithinTheNoiseModel) {
  const io::Sequence seq = io::ReadSequence(Seq());
  const auto& k = seq.camera.intrinsics;
  const cv::Matx33d K(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  const std::vector<double> dist(k.distortion.begin(), k.distortion.end());
  std::vector<cv::Point2f> pixels;
  for (int v = 0; v < k.height; v += 4) {
    for (int u = 0; u < k.width; u += 4) pixels.emplace_back(u, v);
  }
  std::vector<cv::Point2f> normalised;
  cv::undistortPoints(pixels, normalised, K, dist, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 1e-9));
  const double noise = 1.4e-3;
  std::size_t compared = 0, agreed = 0;
  for (std::size_t i = 5; i + 1 < seq.frames.size(); i += 9) {
    const std::size_t j = i + 1;
    const cv::Mat di = cv::imread(seq.frames[i].depth.string(), cv::IMREAD_UNCHANGED);
    const cv::Mat dj = cv::imread(seq.frames[j].depth.string(), cv::IMREAD_UNCHANGED);
    const core::Pose3 T_j_i = (*seq.groundtruth)[j].pose.Inverse() * (*seq.groundtruth)[i].pose;
    std::vector<cv::Point3f> points;
    for (std::size_t p = 0; p < pixels.size(); ++p) {
      const int u = static_cast<int>(pixels[p].x), v = static_cast<int>(pixels[p].y);
      const double z = di.at<std::uint16_t>(v, u) / k.depth_scale;
      if (z <= 0) continue;
      const Eigen::Vector3d X =
          T_j_i * Eigen::Vector3d(normalised[p].x * z, normalised[p].y * z, z);
      if (X.z() > 0.3) points.emplace_back(X.x(), X.y(), X.z());
    }
    std::vector<cv::Point2f> projected;
    cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, dist, projected);
    for (std::size_t p = 0; p < points.size(); ++p) {
      const int u = static_cast<int>(std::floor(projected[p].x));
      const int v = static_cast<int>(std::floor(projected[p].y));
      if (u < 0 || v < 0 || u + 1 >= k.width || v + 1 >= k.height) continue;
      double lo = 1e9, hi = -1e9;
      bool valid = true;
      for (int dv = 0; dv <= 1; ++dv) {
        for (int du = 0; du <= 1; ++du) {
          const double d = dj.at<std::uint16_t>(v + dv, u + du) / k.depth_scale;
          valid &= d > 0;
          lo = std::min(lo, d), hi = std::max(hi, d);
        }
      }
      if (!valid) continue;
      const double z = points[p].z;
      const double sigma = std::sqrt(2.0) * noise * z * z + 1.0 / k.depth_scale;
      ++compared;
      if (z > lo - 3 * sigma && z < hi + 3 * sigma) ++agreed;
    }
  }
  ASSERT_GT(compared, 20000u);
  EXPECT_GE(static_cast<double>(agreed) / compared, 0.95) << agreed << " of " << compared;
}

TEST_F(Simulated, LaserEndPointsLieOnTheScene) {
  const io::LaserLog log = io::ReadLaserInput(Seq());
  EXPECT_EQ(log.scans.size(), summary_.scans);
  const auto body = io::ReadTumTrajectory(Seq() / "body_groundtruth.txt");
  const io::CameraConfig camera = io::ReadCameraYaml(Seq() / "camera.yaml");
  // Rebuild the scene the simulator used (same options and seed).
  const SimOptions options = Fast();
  const Midline midline(options.roadway);
  const MotionPlan plan(midline, options.motion, options.roadway.drive_length);
  const core::Pose3 T_W_map = plan.BodyAt(0.0);
  std::size_t checked = 0, on_surface = 0;
  const auto& scan = log.scans[log.scans.size() / 3];
  const auto T_map_body = body.At(scan.stamp);
  ASSERT_TRUE(T_map_body.has_value());
  const core::Pose3 T_W_laser = T_W_map * *T_map_body * camera.mounting.T_body_laser;
  const Scene scene = BuildScene(options);
  for (std::size_t i = 0; i < scan.ranges.size(); i += 3) {
    if (!scan.IsReturn(i)) continue;
    const double a = scan.Angle(i);
    const Eigen::Vector3d p =
        T_W_laser * Eigen::Vector3d(scan.ranges[i] * std::cos(a), scan.ranges[i] * std::sin(a), 0);
    ++checked;
    if (scene.DistanceTo(p) < 3.0 * options.laser.noise + 1e-3) ++on_surface;
  }
  ASSERT_GT(checked, 100u);
  EXPECT_GE(static_cast<double>(on_surface) / checked, 0.99) << on_surface << " of " << checked;
}

TEST_F(Simulated, OrbFindsEnoughFeatures) {
  const io::Sequence seq = io::ReadSequence(Seq());
  auto orb = cv::ORB::create(1000, 1.2f, 8);
  std::size_t frames = 0, rich = 0;
  for (std::size_t i = 0; i < seq.frames.size(); i += 4) {
    std::vector<cv::KeyPoint> keypoints;
    orb->detect(cv::imread(seq.frames[i].rgb.string(), cv::IMREAD_GRAYSCALE), keypoints);
    ++frames;
    rich += keypoints.size() >= 500;
  }
  EXPECT_GE(static_cast<double>(rich) / frames, 0.95);
}

TEST_F(Simulated, SameSeedSameFilesOtherSeedOtherNoise) {
  testing::TempDir other;
  SimOptions o = Fast();
  o.threads = 1;  // a different thread count must not change anything either
  pipeline::Simulate(o, other / "again");
  for (const char* f : {"groundtruth.txt", "laser.txt", "odom.txt", "rgb/1000.500000.png",
                        "depth/1000.500000.png", "obstacles.yaml", "roadway.yaml"}) {
    EXPECT_EQ(io::FileChecksum(Seq() / f), io::FileChecksum(other / "again" / f)) << f;
  }
  o.seed = 2;
  pipeline::Simulate(o, other / "seed2");
  EXPECT_NE(io::FileChecksum(Seq() / "depth/1000.500000.png"),
            io::FileChecksum(other / "seed2" / "depth/1000.500000.png"));
  EXPECT_EQ(io::FileChecksum(Seq() / "groundtruth.txt"),
            io::FileChecksum(other / "seed2" / "groundtruth.txt"));  // motion has no noise
}

TEST(SimOptions, PresetsValidateAndConfigRoundTrips) {
  for (const auto& name : PresetNames()) {
    std::string why;
    EXPECT_TRUE(Preset(name).IsValid(&why)) << name << ": " << why;
  }
  EXPECT_THROW(Preset("nowhere"), std::invalid_argument);
  testing::TempDir dir;
  SimOptions o = Preset("junction");
  io::ConfigWriter writer;
  Fields(writer, o);
  testing::WriteText(dir / "sim.yaml", writer.Text());
  SimOptions back;
  io::ConfigReader reader(dir / "sim.yaml");
  Fields(reader, back);
  reader.Finish();
  EXPECT_TRUE(back.roadway.junction);
  EXPECT_EQ(back.roadway.mesh_step, 0.25);
  EXPECT_EQ(back.camera.rate, 10.0);
  EXPECT_TRUE(back.motion.cut_stops.empty());
  testing::WriteText(dir / "bad.yaml", "roadway:\n  width: 4\n  widht: 5\n");
  testing::ExpectErrorContaining<io::DataError>(
      [&] {
        io::ConfigReader r(dir / "bad.yaml");
        SimOptions x;
        Fields(r, x);
        r.Finish();
      },
      "bad.yaml:3: unknown key 'roadway.widht'");
  // A repeated key is an error, not the first of the two silently winning.
  testing::WriteText(dir / "twice.yaml", "roadway:\n  width: 4\n  width: 5\n");
  testing::ExpectErrorContaining<io::DataError>([&] { io::ConfigReader r(dir / "twice.yaml"); },
                                                "twice.yaml:3: duplicate key 'width'");
  SimOptions invalid = Fast();
  invalid.roadway.width = 1.0;
  EXPECT_THROW(pipeline::Simulate(invalid, dir / "x"), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir / "x"));
}

// configs/sim-handheld.yaml on the `small` preset: a camera swept as a hand holds it, 52 degrees/s
// of yaw at the peak (25 degrees over 3 s periods), at 30 frames a second.
TEST(SimOptions, HandHeldSweepConfig) {
  SimOptions o = Preset("small");
  io::ConfigReader reader(fs::path(HEADWAY_SOURCE_DIR) / "configs" / "sim-handheld.yaml");
  Fields(reader, o);
  reader.Finish();
  std::string why;
  ASSERT_TRUE(o.IsValid(&why)) << why;
  EXPECT_EQ(o.camera.rate, 30.0);
  const Midline midline(o.roadway);
  const MotionPlan plan(midline, o.motion, o.roadway.drive_length);
  auto yaw = [&](double t) {
    return core::BodyAnglesFromRotation(plan.BodyAt(t).RotationMatrix()).yaw;
  };
  // At the start the machine stands on the midline, so the yaw rate is the sweep's alone:
  // 25 degrees x 2 pi x 3 / 9 s.
  const double rate = (yaw(0.01) - yaw(0.0)) / 0.01 * 180.0 / M_PI;
  EXPECT_NEAR(rate, 25.0 * 2.0 * M_PI * 3.0 / 9.0, 0.5);
  // Half a period later (1.5 s) it sweeps back as fast.
  EXPECT_NEAR((yaw(1.51) - yaw(1.5)) / 0.01 * 180.0 / M_PI, -rate, 1.0);
  SimOptions bad = o;
  bad.motion.oscillation_speedup = 0.0;
  EXPECT_FALSE(bad.IsValid(&why));
}

TEST(Simulate, RefusesToReplaceAForeignFolder) {
  testing::TempDir dir;
  fs::create_directories(dir / "mine");
  testing::WriteText(dir / "mine" / "precious.txt", "keep");
  EXPECT_THROW(pipeline::Simulate(Fast(), dir / "mine"), std::runtime_error);
  EXPECT_TRUE(fs::exists(dir / "mine" / "precious.txt"));
}

}  // namespace
}  // namespace headway::sim
