#pragma once
// `headway loopclose`: place recognition over keyframes with a bag of binary words, checked in
// time and space, verified geometrically with the odometry's RANSAC + SVD + ICP.

#include <cstdint>
#include <string>
#include <vector>

#include "headway/core/features.hpp"
#include "headway/core/pose_graph.hpp"
#include "headway/core/progress.hpp"
#include "headway/core/rgbd_frames.hpp"
#include "headway/core/trajectory.hpp"
#include "headway/core/vocabulary.hpp"
#include "headway/odometry/rgbd_odometry.hpp"

namespace headway::loopclose {

struct TrainOptions {
  int branching = 8;
  int levels = 4;                   // 8^4 = 4096 words
  int iterations = 6;               // k-medians iterations per node
  int descriptors_per_frame = 150;  // sampled from each training frame
  std::uint64_t seed = 1;
};

// Hierarchical k-medians (bitwise majority) over ORB descriptors; each frame is a document for
// the idf weights.
core::Vocabulary TrainVocabulary(const std::vector<core::FrameFeatures>& frames,
                                 const TrainOptions& options = {});

struct LoopOptions {
  // The paper's rule: a candidate scores at least alpha times the keyframe's score against its
  // previous keyframe (the same view a moment earlier), so the bar follows how distinctive the
  // view's words are, not a fixed score; min_score is the floor for views whose words are so
  // common that even that reference is near 0.
  double alpha = 0.5;
  double min_score = 0.03;
  // Seconds between the two keyframes: nearer in time the odometry chain and its window already
  // join them (3 m of travel at the roadheader's 0.3 m/s).
  double min_gap = 10.0;
  // Keyframes in a row whose best candidates lie within 3 keyframes of each other (DBoW2's and
  // ORB-SLAM's temporal consistency: one keyframe's match alone may be chance).
  int consistency = 2;
  int candidates = 3;  // best-scoring candidates verified per keyframe, at most
  // Metres between the two keyframes in the odometry, plus 5 % of the path travelled between
  // them: the same scene seen from either side of a 4-6 m roadway, and a drift bound six times
  // the visual odometry's (0.86 % over 10 m on the simulated roadway).
  double max_distance = 6.0;
  // RANSAC inliers to accept a loop: more than the odometry's 15, since the two frames are not
  // known to overlap at all (the odometry's pairs are neighbours in time).
  int min_inliers = 40;
  // Metres, plus 5 % of the path: the most a loop may correct the odometry's relative pose (the
  // simulated roadway's visual odometry ends 1.1 m RMS off after 120 m in and out).
  double max_correction = 1.5;
  int threads = 0;  // keyframes verified at once (0: all cores); the loops do not depend on it
  bool IsValid(std::string* why) const;
};

struct Loop {
  int from = 0;        // earlier keyframe (frame index)
  int to = 0;          // later keyframe
  double score = 0.0;  // BoW score
  int inliers = 0;
  core::Pose3 T_from_to;
  core::Matrix6d information = core::Matrix6d::Identity();
};

struct LoopResult {
  std::vector<Loop> loops;
  std::size_t candidates = 0;  // passed the BoW, time and space tests
  std::size_t verified = 0;    // of those, passed geometric verification
  double seconds = 0.0;
};

// Loops among `keyframes` of `source` (seen by `camera`), from their features and the odometry's
// keyframe graph; registration by the odometry's RANSAC, SVD and ICP with `registration`.
LoopResult DetectLoops(const core::RgbdFrames& source, const core::CameraIntrinsics& camera,
                       const std::vector<core::FrameFeatures>& frames,
                       const std::vector<core::KeyframeEntry>& keyframes,
                       const core::PoseGraph3& graph, const core::Vocabulary& vocabulary,
                       const LoopOptions& options = {},
                       const odometry::RegistrationOptions& registration = {},
                       const core::ProgressFn& progress = {});

template <typename Io>
void Fields(Io& io, LoopOptions& o) {
  io.Section("loopclose");
  io.Field("alpha", o.alpha);
  io.Field("min_score", o.min_score);
  io.Field("min_gap", o.min_gap);
  io.Field("consistency", o.consistency);
  io.Field("candidates", o.candidates);
  io.Field("max_distance", o.max_distance);
  io.Field("min_inliers", o.min_inliers);
  io.Field("max_correction", o.max_correction);
  io.Field("threads", o.threads);
  io.EndSection();
}

}  // namespace headway::loopclose
