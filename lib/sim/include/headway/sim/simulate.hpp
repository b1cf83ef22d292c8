#pragma once
// `headway simulate`: a synthetic roadway recording with exact ground truth (pipeline::Simulate
// writes it as a folder in the TUM layout, docs/formats.md, "simulate output").

#include <functional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "headway/core/frames.hpp"
#include "headway/core/progress.hpp"
#include "headway/core/roadway.hpp"
#include "headway/core/scan.hpp"
#include "headway/core/trajectory.hpp"
#include "headway/sim/options.hpp"
#include "headway/sim/scene.hpp"

namespace headway::sim {

// The scene RenderFrames renders for these options, in its gravity-aligned roadway frame W
// (T_W_map = the first body pose of the motion plan).
Scene BuildScene(const SimOptions& options);
// The same scene in the run's map frame (the frame of groundtruth.txt and of every map), for
// checking maps against the true surfaces.
Scene BuildMapScene(const SimOptions& options);

// A simulated recording, all but its images, in the map frame (the body frame at the first
// frame).
struct Recording {
  core::CameraConfig camera;
  std::vector<double> stamps;                    // RGB-D frames, seconds (whole microseconds)
  core::Trajectory groundtruth;                  // T_map_camera at the frames
  core::Trajectory body_groundtruth;             // T_map_body at the frames
  core::Trajectory odometry;                     // track odometry T_odom_body: slip, drift, noise
  std::vector<core::BodyPoseReport> body_poses;  // the true body pose against the design, a frame
  std::vector<core::LaserScan> scans;            // laser frame, at the laser's own rate
  core::RoadwayDesign design;                    // the roadway as designed, map frame
  std::vector<core::Obstacle> obstacles;         // what appears in front of the machine (plan)
  double duration = 0.0;                         // seconds
  double path_length = 0.0;                      // metres the body travelled
};

// The motion, truth, odometry and laser scans of `options`. Throws std::invalid_argument for
// invalid options.
Recording PlanRecording(const SimOptions& options);

// Receives frame `frame` of the recording: colour CV_8UC3 (BGR), depth CV_16UC1 (the camera's
// depth_scale per metre). Called from the render threads, in any order.
using FrameSink =
    std::function<void(std::size_t frame, const cv::Mat& colour, const cv::Mat& depth)>;

struct RenderSummary {
  double seconds = 0.0;  // wall time rendering (and in the sink)
  std::size_t triangles = 0;
  int threads = 1;
};

// Renders every frame of `recording` (PlanRecording of the same options) into `sink`; the first
// exception, the sink's included, stops the rendering and is rethrown. `progress` hears of each
// frame rendered (from the worker threads).
RenderSummary RenderFrames(const SimOptions& options, const Recording& recording,
                           const FrameSink& sink, const core::ProgressFn& progress = {});

}  // namespace headway::sim
