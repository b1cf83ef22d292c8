#pragma once
// `headway extract`: ORB keypoints spread over each colour image by grid bucketing, undistorted,
// and lifted to 3D with the depth image.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "headway/core/camera.hpp"
#include "headway/core/features.hpp"
#include "headway/core/progress.hpp"
#include "headway/core/rgbd_frames.hpp"

namespace headway::features {

// The colour camera's own focal length, estimated from the frames when camera.yaml gives one
// pinhole (for depth) and colour may not be registered to depth: odometry::EstimateColorFocal,
// which `headway extract` runs after extracting.
struct ColorCalibrationOptions {
  bool enabled = true;
  int pairs = 30;  // frame pairs sampled evenly over the sequence
  // Seconds from a pair's first frame to its second (frames from the median stamp step, at
  // least 1). Half a second of hand-held or machine motion moves keypoints by tens of pixels, so
  // the flow that scales with the focal length outweighs the keypoints' own pixel of noise;
  // at 5 frames (0.17 s) the estimate was biased 1-2 % high on 7-Scenes (docs/odometry.md).
  double gap_seconds = 0.5;
  double min_ratio = 0.75;  // search range of colour focal / depth focal
  double max_ratio = 1.25;
  double truncation = 3.0;    // pixels: a larger reprojection residual counts as this much
  double min_change = 0.02;   // the estimate replaces 1 when it differs from it by more than this,
  double significance = 4.0;  // ... by more than this many standard errors,
  // ... and its standard error is at most this. Not a precision target (significance decides):
  // above 3 % the pairs disagree far more than keypoint noise explains (0.3-0.6 % on 7-Scenes),
  // so one focal ratio does not describe the data and the given pinhole is kept.
  double max_sigma = 0.03;
  int min_pairs = 10;                    // frame pairs registered by depth alone, at least, ...
  double max_translation_sigma = 0.015;  // ... each in all directions to this (metres, 1 sigma)
};

// Defaults for ORB's pyramid and FAST thresholds are ORB-SLAM2's for 640x480 RGB-D (its TUM
// settings: 1000 features, 8 levels of 1.2, FAST 20 with 7 where a cell has too few, border 19).
struct ExtractOptions {
  int features = 1000;         // keypoints kept per frame
  int levels = 8;              // pyramid levels
  double scale = 1.2;          // pyramid scale factor
  int fast_threshold = 20;     // FAST threshold (grey levels)
  int min_fast_threshold = 7;  // fallback threshold when too few keypoints pass the first
  int edge_threshold = 19;     // border without keypoints, pixels (and the descriptor patch)
  // Bucketing grid: each cell keeps its share of the best, so that keypoints spread over the
  // image (cells of 80 x 80 px at 640 x 480) rather than crowd on one textured patch.
  int grid_cols = 8;
  int grid_rows = 6;
  double oversample = 2.0;  // ORB detects this many times `features` before bucketing
  int depth_window = 2;     // radius (pixels) searched for the nearest valid depth
  double min_depth = 0.1;   // metres; readings outside [min, max] are ignored
  double max_depth = 10.0;
  int threads = 0;  // 0 = all cores
  ColorCalibrationOptions color_calibration;

  bool IsValid(std::string* why) const;
};

struct ExtractResult {
  std::vector<core::FrameFeatures> frames;  // one per sequence frame, in order
  std::size_t keypoints = 0;                // over all frames
  std::size_t with_depth = 0;               // keypoints with a 3D point
  double seconds = 0.0;
  int threads = 1;
  // With keep_detected: per frame, the pixels (distorted, colour image) ORB detected its
  // keypoints at, in FrameFeatures order; empty for `known` frames.
  std::vector<std::vector<Eigen::Vector2f>> detected;
};

// The features of every frame of `source`, seen by `camera`. Throws core::DataError naming the
// image when one is unreadable, of the wrong type or size. `progress` hears of each frame done
// (from the worker threads). `known`: frames already extracted with these options and this
// camera (FrameFeatures::frame = index in `source`), taken as they are.
ExtractResult ExtractFeatures(const core::RgbdFrames& source, const core::CameraIntrinsics& camera,
                              const ExtractOptions& options = {},
                              const core::ProgressFn& progress = {},
                              std::vector<core::FrameFeatures> known = {},
                              bool keep_detected = false);

// Frames' features (FrameFeatures::frame = index in `source`) extracted with another colour
// pinhole (or none) and detected at `detected` (ExtractResult::detected, one list a frame), as
// ExtractFeatures would give them with `camera`: ORB does not see the pinhole, so the keypoints
// and descriptors stay, and they are undistorted and lifted again. Throws core::DataError for an
// unreadable depth image, std::invalid_argument for lists that do not fit the frames.
std::vector<core::FrameFeatures> Relift(const core::RgbdFrames& source,
                                        const core::CameraIntrinsics& camera,
                                        const ExtractOptions& options,
                                        std::vector<core::FrameFeatures> frames,
                                        const std::vector<std::vector<Eigen::Vector2f>>& detected);

template <typename Io>
void Fields(Io& io, ExtractOptions& o) {
  io.Section("extract");
  io.Field("features", o.features);
  io.Field("levels", o.levels);
  io.Field("scale", o.scale);
  io.Field("fast_threshold", o.fast_threshold);
  io.Field("min_fast_threshold", o.min_fast_threshold);
  io.Field("edge_threshold", o.edge_threshold);
  io.Field("grid_cols", o.grid_cols);
  io.Field("grid_rows", o.grid_rows);
  io.Field("oversample", o.oversample);
  io.Field("depth_window", o.depth_window);
  io.Field("min_depth", o.min_depth);
  io.Field("max_depth", o.max_depth);
  io.Field("threads", o.threads);
  io.Section("color_calibration");
  io.Field("enabled", o.color_calibration.enabled);
  io.Field("pairs", o.color_calibration.pairs);
  io.Field("gap_seconds", o.color_calibration.gap_seconds);
  io.Field("min_ratio", o.color_calibration.min_ratio);
  io.Field("max_ratio", o.color_calibration.max_ratio);
  io.Field("truncation", o.color_calibration.truncation);
  io.Field("min_change", o.color_calibration.min_change);
  io.Field("significance", o.color_calibration.significance);
  io.Field("max_sigma", o.color_calibration.max_sigma);
  io.Field("min_pairs", o.color_calibration.min_pairs);
  io.Field("max_translation_sigma", o.color_calibration.max_translation_sigma);
  io.EndSection();
  io.EndSection();
}

}  // namespace headway::features
