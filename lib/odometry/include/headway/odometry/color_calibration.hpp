#pragma once
// The colour camera's focal length estimated from the frames, for sequences whose colour is not
// registered to depth while camera.yaml gives one pinhole, the depth camera's (7-Scenes, raw
// Kinect logs). `headway extract` runs it when camera.yaml gives no colour pinhole.

#include <string>
#include <vector>

#include "headway/core/camera.hpp"
#include "headway/core/features.hpp"
#include "headway/core/rgbd_frames.hpp"
#include "headway/features/extract.hpp"
#include "headway/odometry/rgbd_odometry.hpp"

namespace headway::odometry {

struct ColorFocalEstimate {
  bool applied = false;  // differs from the depth pinhole by more than min_change, and certain
  double ratio = 1.0;    // colour focal / depth focal that fits best
  double sigma = 0.0;    // its standard error, from the spread of the pairs' own ratios
  int pairs = 0;         // frame pairs registered by depth alone and used
  int outliers = 0;      // ... and left out, their own best ratio far from the others'
  int residuals = 0;     // keypoint reprojections per trial pinhole
  core::Pinhole color;   // the depth camera's principal point, its focal lengths times ratio
  double seconds = 0.0;
  // The sampled frames' features (frame = index in the sequence) as extract gives them with the
  // pinhole decided: the depth one, or the colour one when the estimate is applied.
  std::vector<core::FrameFeatures> sampled;
  std::string summary;  // one line: the estimate, and whether it is used and why
};

// Depth alone registers frame pairs `gap` frames apart (point-to-plane ICP, started from the
// features' RANSAC motion). For each trial focal ratio s in [min_ratio, max_ratio] every matched
// keypoint is lifted through the colour pinhole (s·fx, s·fy, cx, cy), moved by the depth motion
// and projected into the other frame, and the truncated squared pixel residuals are summed.
// Keypoint flow scales with the colour camera's focal length, the depth motion does not, so
// the sum is least at the colour camera's ratio; registered depth gives 1. Deterministic.
// Extracts the sampled frames' features itself (`options`); `camera` must give no colour
// pinhole. Throws core::DataError for an unreadable image.
ColorFocalEstimate EstimateColorFocal(const core::RgbdFrames& source,
                                      const core::CameraIntrinsics& camera,
                                      const features::ExtractOptions& options,
                                      const OdometryOptions& odometry = {});

}  // namespace headway::odometry
