#pragma once
// `headway match`: brute-force Hamming matching of each frame with the frames before it.

#include <string>
#include <vector>

#include "headway/core/features.hpp"
#include "headway/core/progress.hpp"

namespace headway::features {

struct MatchOptions {
  int window = 1;  // match each frame with this many previous frames
  // The paper's filter: keep a match when its distance < max(min_factor * the pair's minimum
  // distance, distance_floor); the floor (bits of 256) keeps a pair whose best match is nearly
  // exact from refusing every other good one.
  double min_factor = 2.0;
  int distance_floor = 30;
  bool cross_check = true;  // mutual best matches only
  double ratio = 0.0;       // Lowe's ratio test on the two best (0 = off)
  int threads = 0;          // 0 = all cores

  bool IsValid(std::string* why) const;
};

// Matches of a frame pair: query = keypoint of `a`, train = keypoint of `b`, sorted by query.
core::FrameMatches MatchPair(const core::FrameFeatures& a, const core::FrameFeatures& b,
                             const MatchOptions& options);

// For every frame k and every j in [k - window, k - 1]: the pair (j, k). In order of k, then j.
// `progress` hears of each frame pair done (from the worker threads).
std::vector<core::FrameMatches> MatchSequence(const std::vector<core::FrameFeatures>& frames,
                                              const MatchOptions& options = {},
                                              const core::ProgressFn& progress = {});

template <typename Io>
void Fields(Io& io, MatchOptions& o) {
  io.Section("match");
  io.Field("window", o.window);
  io.Field("min_factor", o.min_factor);
  io.Field("distance_floor", o.distance_floor);
  io.Field("cross_check", o.cross_check);
  io.Field("ratio", o.ratio);
  io.Field("threads", o.threads);
  io.EndSection();
}

}  // namespace headway::features
