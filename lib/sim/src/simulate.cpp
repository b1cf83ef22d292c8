#include "headway/sim/simulate.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <random>
#include <stdexcept>
#include <thread>

#include "headway/core/frames.hpp"
#include "headway/core/options.hpp"
#include "headway/sim/motion.hpp"
#include "render.hpp"
#include "roadway_scene.hpp"
#include "seed.hpp"

namespace headway::sim {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

core::Pose3 SensorMount(const std::vector<double>& position, const core::Pose3& axes,
                        double tilt_deg) {
  // Tilt is a pitch about the body X axis (negative looks down).
  const Eigen::Matrix3d tilt =
      Eigen::AngleAxisd(tilt_deg / kRadToDeg, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return core::Pose3(Eigen::Matrix3d(tilt * axes.RotationMatrix()),
                     Eigen::Vector3d(position[0], position[1], position[2]));
}

std::vector<core::Obstacle> PlanningObstacles(const Midline& midline, const RoadwayOptions& r,
                                              const core::Pose3& T_map_W) {
  // Appear while the machine advances: a parked shuttle car, a walking person crossing, a box.
  auto at = [&](double chainage, double lateral) {
    const Eigen::Vector3d p =
        T_map_W * (midline.Point(midline.start_chainage() + chainage) +
                   lateral * midline.Right(midline.start_chainage() + chainage));
    return Eigen::Vector2d(p.x(), p.y());
  };
  const double d = r.drive_length;
  std::vector<core::Obstacle> list;
  core::Obstacle car;
  car.id = "shuttle_car";
  car.polygon = {{-0.6, -1.2}, {0.6, -1.2}, {0.6, 1.2}, {-0.6, 1.2}};
  car.position = at(0.6 * d + 6.0, -0.9);
  car.appear = 5.0;
  list.push_back(car);
  core::Obstacle person;
  person.id = "person";
  person.radius = 0.35;
  person.position = at(0.4 * d + 6.0, 1.8);
  person.appear = 8.0;
  person.vanish = 20.0;
  const Eigen::Vector3d across = T_map_W.rotation() * (-midline.Right(midline.start_chainage()));
  person.velocity = 0.2 * Eigen::Vector2d(across.x(), across.y()).normalized();
  list.push_back(person);
  core::Obstacle box;
  box.id = "pallet";
  box.polygon = {{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}};
  box.position = at(0.8 * d + 6.0, 0.5);
  box.appear = 12.0;
  list.push_back(box);
  return list;
}

}  // namespace

Scene BuildScene(const SimOptions& options) {
  const Midline midline(options.roadway);
  return Scene(internal::BuildRoadwayTriangles(midline, options.roadway, options.seed));
}

Scene BuildMapScene(const SimOptions& options) {
  const Midline midline(options.roadway);
  const MotionPlan plan(midline, options.motion, options.roadway.drive_length);
  const core::Pose3 T_map_W = plan.BodyAt(0.0).Inverse();
  std::vector<Triangle> triangles =
      internal::BuildRoadwayTriangles(midline, options.roadway, options.seed);
  const Eigen::Matrix3f R = T_map_W.RotationMatrix().cast<float>();
  const Eigen::Vector3f t = T_map_W.translation().cast<float>();
  for (Triangle& tri : triangles) {
    tri.a = R * tri.a + t;
    tri.b = R * tri.b + t;
    tri.c = R * tri.c + t;
  }
  return Scene(std::move(triangles));
}

Recording PlanRecording(const SimOptions& options) {
  core::RequireValid(options);
  const Midline midline(options.roadway);
  const MotionPlan plan(midline, options.motion, options.roadway.drive_length);
  const Scene scene = BuildScene(options);

  // Map frame = body frame at the first frame.
  const core::Pose3 T_map_W = plan.BodyAt(0.0).Inverse();

  Recording r;
  r.camera.intrinsics = *core::TumPresetFromName(options.camera.intrinsics);
  r.camera.intrinsics.width = options.camera.width;
  r.camera.intrinsics.height = options.camera.height;
  r.camera.mounting.T_body_camera =
      SensorMount(options.camera.position, core::DefaultBodyCamera(), options.camera.tilt);
  r.camera.mounting.T_body_laser = SensorMount(options.laser.position, core::DefaultBodyLaser(), 0);
  r.duration = plan.Duration();

  // Timelines.
  const double t0 = options.motion.start_time;
  const auto n_frames =
      static_cast<std::size_t>(std::floor(plan.Duration() * options.camera.rate)) + 1;
  const auto n_scans =
      static_cast<std::size_t>(std::floor(plan.Duration() * options.laser.rate)) + 1;
  auto round6 = [](double t) { return std::round(t * 1e6) / 1e6; };
  r.stamps.resize(n_frames);
  std::vector<core::Pose3> bodies(n_frames);  // T_map_body
  for (std::size_t k = 0; k < n_frames; ++k) {
    r.stamps[k] = round6(t0 + static_cast<double>(k) / options.camera.rate);
    bodies[k] = T_map_W * plan.BodyAt(r.stamps[k] - t0);
  }

  // Ground truth and design.
  std::vector<Eigen::Vector3d> map_midline;
  const core::RoadwayDesign design_W = midline.Design(options.roadway);
  for (const auto& p : design_W.midline()) map_midline.push_back(T_map_W * p);
  r.design = core::RoadwayDesign(map_midline, design_W.section());
  for (std::size_t k = 0; k < n_frames; ++k) {
    r.body_groundtruth.Add(r.stamps[k], bodies[k]);
    r.groundtruth.Add(r.stamps[k], bodies[k] * r.camera.mounting.T_body_camera);
    if (k > 0) r.path_length += (bodies[k].translation() - bodies[k - 1].translation()).norm();
    r.body_poses.push_back(core::ReportBodyPose(bodies[k], &r.design));
  }

  // Track odometry with slip, heading drift and noise.
  {
    std::mt19937_64 rng(internal::StreamSeed(options.seed, 0, 7));
    std::normal_distribution<double> gauss(0.0, 1.0);
    const auto& o = options.odometry;
    core::Pose3 pose = core::Pose3::Identity();
    r.odometry.Add(r.stamps[0], pose);
    for (std::size_t k = 1; k < n_frames; ++k) {
      const core::Pose3 delta = bodies[k - 1].Inverse() * bodies[k];
      const double dist = delta.translation().norm();
      Eigen::Vector3d t = delta.translation() * (1.0 + o.scale_error);
      for (int i = 0; i < 3; ++i) t[i] += o.translation_noise * gauss(rng) * (i == 2 ? 0.3 : 1.0);
      const double dyaw = (o.yaw_drift * dist + o.yaw_noise * gauss(rng)) / kRadToDeg;
      const Eigen::Matrix3d R =
          Eigen::AngleAxisd(dyaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
          delta.RotationMatrix();
      pose = pose * core::Pose3(R, t);
      r.odometry.Add(r.stamps[k], pose);
    }
  }

  // Laser scans.
  r.scans.resize(n_scans);
  for (std::size_t k = 0; k < n_scans; ++k) {
    const double t = round6(t0 + static_cast<double>(k) / options.laser.rate);
    const core::Pose3 T_W_laser = plan.BodyAt(t - t0) * r.camera.mounting.T_body_laser;
    r.scans[k] = internal::ScanLaser(scene, options.laser, T_W_laser, t,
                                     internal::StreamSeed(options.seed, k, 3));
  }
  r.obstacles = PlanningObstacles(midline, options.roadway, T_map_W);
  return r;
}

RenderSummary RenderFrames(const SimOptions& options, const Recording& recording,
                           const FrameSink& sink, const core::ProgressFn& progress) {
  core::RequireValid(options);
  const Midline midline(options.roadway);
  const MotionPlan plan(midline, options.motion, options.roadway.drive_length);
  const Scene scene = BuildScene(options);
  const internal::Texturer texturer(options.seed);
  const core::Pose3 T_W_map = plan.BodyAt(0.0);
  const core::CameraConfig& camera = recording.camera;
  const std::size_t n_frames = recording.stamps.size();

  // Frames in parallel; each frame's noise depends only on (seed, frame).
  const std::vector<Eigen::Vector3f> rays = internal::PixelRays(camera.intrinsics);
  const internal::RenderContext ctx{scene,          texturer,        rays, camera.intrinsics,
                                    options.camera, options.lighting};
  const int threads = options.threads > 0
                          ? options.threads
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  std::atomic<std::size_t> next{0}, rendered{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  const auto start = std::chrono::steady_clock::now();
  auto worker = [&]() {
    internal::VisibilityBuffer visibility(rays, camera.intrinsics.width, camera.intrinsics.height);
    for (std::size_t k = next++; k < n_frames; k = next++) {
      try {
        const core::Pose3 T_W_camera =
            T_W_map * recording.body_groundtruth[k].pose * camera.mounting.T_body_camera;
        const auto frame = internal::RenderFrame(ctx, visibility, T_W_camera,
                                                 internal::StreamSeed(options.seed, k, 1));
        sink(k, frame.colour, frame.depth);
        if (progress) progress(++rendered, n_frames);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = n_frames;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int i = 0; i < threads; ++i) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  RenderSummary summary;
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary.triangles = scene.triangles().size();
  summary.threads = threads;
  return summary;
}

}  // namespace headway::sim
