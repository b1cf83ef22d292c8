#pragma once
// 3D-3D pairs of matched keypoints, as RANSAC and the refinement take them.

#include <vector>

#include "headway/core/features.hpp"
#include "icp.hpp"

namespace headway::odometry::internal {

// The pairs of matched keypoints that both have depth (ref = a's points, cur = b's), with each
// pair's keypoint noise in pixels: a keypoint found at pyramid level l is located to about
// pixel_sigma * 1.2^l pixels. `focal` (pixels) turns it into metres across the viewing ray.
// Matches naming keypoints the frames lack are skipped.
FeaturePairs LiftMatches(const core::FrameFeatures& a, const core::FrameFeatures& b,
                         const core::FrameMatches& m, double pixel_sigma, double focal);

// The pairs at indices `keep`.
FeaturePairs Subset(const FeaturePairs& all, const std::vector<int>& keep);

}  // namespace headway::odometry::internal
