#include "feature_pairs.hpp"

#include <algorithm>
#include <cmath>

namespace headway::odometry::internal {

FeaturePairs LiftMatches(const core::FrameFeatures& a, const core::FrameFeatures& b,
                         const core::FrameMatches& m, double pixel_sigma, double focal) {
  FeaturePairs out;
  out.focal = focal;
  for (const auto& x : m.matches) {
    if (x.query >= a.keypoints.size() || x.train >= b.keypoints.size()) continue;
    const auto& ka = a.keypoints[x.query];
    const auto& kb = b.keypoints[x.train];
    if (!ka.point.allFinite() || !kb.point.allFinite()) continue;
    out.ref.push_back(ka.point.cast<double>());
    out.cur.push_back(kb.point.cast<double>());
    out.pixel_sigma.push_back(pixel_sigma * std::pow(1.2, std::max(ka.octave, kb.octave)));
  }
  return out;
}

FeaturePairs Subset(const FeaturePairs& all, const std::vector<int>& keep) {
  FeaturePairs out;
  out.focal = all.focal;
  for (int i : keep) {
    const auto k = static_cast<std::size_t>(i);
    out.ref.push_back(all.ref[k]);
    out.cur.push_back(all.cur[k]);
    out.pixel_sigma.push_back(all.pixel_sigma[k]);
  }
  return out;
}

}  // namespace headway::odometry::internal
