#include "headway/odometry/color_calibration.hpp"

#include <fmt/printf.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include "depth_maps.hpp"
#include "headway/features/lift.hpp"
#include "headway/features/match.hpp"
#include "icp.hpp"
#include "ransac.hpp"

namespace headway::odometry {
namespace {

// The trial pinholes' lifters and projections.
struct Trial {
  double ratio;
  core::Pinhole color;
  features::KeypointLifter lifter;
};

// Sum over the pair's matches, both ways, of min(r^2, truncation^2), r the reprojection residual
// (pixels) of a keypoint lifted in one frame, moved by T_a_b and projected into the other.
// A keypoint without depth under a trial counts as truncated, so every trial sums as many terms.
double PairCost(const Trial& trial, const core::FrameFeatures& a, const core::FrameFeatures& b,
                const core::FrameMatches& m, const cv::Mat& depth_a, const cv::Mat& depth_b,
                const core::Pose3& T_a_b, double truncation) {
  const double t2 = truncation * truncation;
  const core::Pose3 T_b_a = T_a_b.Inverse();
  const core::Pinhole& c = trial.color;
  auto term = [&](const core::Keypoint& from, const cv::Mat& depth, const core::Pose3& T,
                  const core::Keypoint& to) {
    const Eigen::Vector3f p = trial.lifter.Lift(depth, from.u, from.v, {from.u, from.v});
    if (!p.allFinite()) return t2;
    const Eigen::Vector3d q = T * p.cast<double>();
    if (q.z() < 0.1) return t2;
    const double du = c.fx * q.x() / q.z() + c.cx - to.u;
    const double dv = c.fy * q.y() / q.z() + c.cy - to.v;
    return std::min(du * du + dv * dv, t2);
  };
  double cost = 0.0;
  for (const auto& x : m.matches) {
    const auto& ka = a.keypoints[x.query];
    const auto& kb = b.keypoints[x.train];
    cost += term(kb, depth_b, T_a_b, ka) + term(ka, depth_a, T_b_a, kb);
  }
  return cost;
}

// Minimum of a sampled curve, refined by the parabola through it and its neighbours; NaN when
// the minimum lies on the range's edge.
double CurveMinimum(const std::vector<double>& cost, double first, double step) {
  const auto best = std::min_element(cost.begin(), cost.end()) - cost.begin();
  if (best == 0 || best + 1 == static_cast<std::ptrdiff_t>(cost.size())) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  const double l = cost[best - 1], c = cost[best], r = cost[best + 1];
  const double denom = l - 2 * c + r;
  const double offset = denom > 0 ? 0.5 * (l - r) / denom : 0.0;
  return first + (static_cast<double>(best) + offset) * step;
}

// The pairs' cost curves over the trial ratios, summed over the pairs that agree. Pairs whose
// own best ratio lies far from the others' (a wrong motion, a repeated texture) are left out:
// more than 3 robust standard deviations (MAD, at least 1 %) from the median. `sigma` is the
// standard error of the ratio from the pairs' own ratios (a pair's residuals share its motion's
// error, so pairs, not residuals, are the independent samples): the robust spread (MAD) over
// the root of their number, times 1.253 as for a median.
struct Combined {
  std::vector<std::size_t> registered;  // pairs with a curve
  std::vector<std::size_t> used;        // of them, those that agree
  std::vector<double> total;            // the used pairs' curves summed
  int residuals = 0;                    // their terms
  double sigma = 0.0;
};

Combined CombineCurves(const std::vector<std::vector<double>>& curves,
                       const std::vector<int>& terms, double min_ratio, double step) {
  Combined c;
  std::vector<double> own;
  for (std::size_t p = 0; p < curves.size(); ++p) {
    if (curves[p].empty()) continue;
    c.registered.push_back(p);
    own.push_back(CurveMinimum(curves[p], min_ratio, step));
  }
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  std::vector<double> finite;
  for (double r : own) {
    if (std::isfinite(r)) finite.push_back(r);
  }
  double centre = 1.0, spread = 0.0;
  if (!finite.empty()) {
    centre = median(finite);
    std::vector<double> deviation;
    for (double r : finite) deviation.push_back(std::abs(r - centre));
    spread = std::max(0.01, 1.4826 * median(deviation));
  }
  const std::size_t trials = c.registered.empty() ? 0 : curves[c.registered.front()].size();
  c.total.assign(trials, 0.0);
  std::vector<double> deviation;
  for (std::size_t i = 0; i < c.registered.size(); ++i) {
    if (!std::isfinite(own[i]) || std::abs(own[i] - centre) > 3.0 * spread) continue;
    const std::size_t p = c.registered[i];
    c.used.push_back(p);
    c.residuals += terms[p];
    for (std::size_t j = 0; j < trials; ++j) c.total[j] += curves[p][j];
    deviation.push_back(std::abs(own[i] - centre));
  }
  if (!c.used.empty()) {
    c.sigma = 1.253 * 1.4826 * median(deviation) / std::sqrt(static_cast<double>(c.used.size()));
  }
  return c;
}

}  // namespace

ColorFocalEstimate EstimateColorFocal(const core::RgbdFrames& source,
                                      const core::CameraIntrinsics& k,
                                      const features::ExtractOptions& options,
                                      const OdometryOptions& odo) {
  const auto start = std::chrono::steady_clock::now();
  std::string why;
  if (!options.IsValid(&why) || !odo.IsValid(&why)) throw std::invalid_argument(why);
  const features::ColorCalibrationOptions& o = options.color_calibration;
  ColorFocalEstimate out;
  out.color = {k.fx, k.fy, k.cx, k.cy};
  const std::size_t n = source.size();
  if (n < 2) {
    out.summary = "too few frames to estimate the colour focal length";
    return out;
  }
  // The gap in frames, from the median step between colour stamps.
  std::vector<double> steps;
  for (std::size_t i = 1; i < n; ++i) {
    steps.push_back(source.Stamp(i) - source.Stamp(i - 1));
  }
  std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2),
                   steps.end());
  const double step_s = steps[steps.size() / 2];
  const std::size_t gap_frames =
      step_s > 0 ? static_cast<std::size_t>(std::max(1.0, std::round(o.gap_seconds / step_s))) : 1;
  const std::size_t gap = std::min<std::size_t>(gap_frames, n - 1);
  const std::size_t count = std::min<std::size_t>(static_cast<std::size_t>(o.pairs), n - gap);
  std::vector<std::size_t> first;
  for (std::size_t p = 0; p < count; ++p) {
    const std::size_t i = count == 1 ? 0 : (p * (n - 1 - gap) + (count - 1) / 2) / (count - 1);
    if (first.empty() || first.back() != i) first.push_back(i);
  }
  // Features of the sampled frames only, by frame index, extracted in bulk on this thread
  // before each round of pairs (ExtractFeatures sets OpenCV's global thread count, so it must
  // not run beside the pairs' threads).
  features::ExtractOptions extract = options;
  extract.color_calibration.enabled = false;
  std::map<std::size_t, core::FrameFeatures> features_of;
  std::map<std::size_t, std::vector<Eigen::Vector2f>> detected_of;  // ORB's pixels, for Relift
  auto extract_frames = [&](const std::vector<std::size_t>& wanted) {
    std::vector<std::size_t> index;
    for (std::size_t i : wanted) {
      if (features_of.count(i) || std::find(index.begin(), index.end(), i) != index.end()) {
        continue;
      }
      index.push_back(i);
    }
    if (index.empty()) return;
    features::ExtractResult bulk =
        features::ExtractFeatures(core::RgbdFrameSubset(source, index), k, extract, {}, {}, true);
    for (std::size_t j = 0; j < index.size(); ++j) {
      bulk.frames[j].frame = static_cast<std::uint32_t>(index[j]);
      features_of.emplace(index[j], std::move(bulk.frames[j]));
      detected_of.emplace(index[j], std::move(bulk.detected[j]));
    }
  };
  auto features_at = [&](std::size_t i) -> const core::FrameFeatures& { return features_of.at(i); };
  // Hands the sampled features back, numbered as in the sequence (after the pairs are done).
  // With the estimate applied, lifted again through the colour pinhole: ORB's keypoints and
  // descriptors do not depend on it, so extract need not detect them twice.
  auto hand_over = [&]() {
    out.sampled.clear();
    std::vector<std::vector<Eigen::Vector2f>> detected;
    for (auto& [i, f] : features_of) {
      out.sampled.push_back(std::move(f));
      detected.push_back(std::move(detected_of.at(i)));
    }
    if (out.applied) {
      core::CameraIntrinsics with_color = k;
      with_color.color = out.color;
      out.sampled = features::Relift(source, with_color, extract, std::move(out.sampled), detected);
    }
  };

  // A step of a quarter per cent: the parabola refines within it.
  const double step = 0.0025;
  const int trials = static_cast<int>(std::floor((o.max_ratio - o.min_ratio) / step)) + 1;
  std::vector<Trial> grid;
  const features::KeypointLifter lifter(k, options);
  for (int j = 0; j < trials; ++j) {
    const double s = o.min_ratio + j * step;
    const core::Pinhole color{k.fx * s, k.fy * s, k.cx, k.cy};
    grid.push_back({s, color, lifter.WithColor(color)});
  }

  const double focal = 0.5 * (k.fx + k.fy);
  const internal::DepthLoader loader(k, odo.icp.voxel, odo.icp.max_depth, odo.icp.depth_noise);
  auto nearest_trial = [&](double ratio) -> const Trial& {
    const long j = std::lround((ratio - o.min_ratio) / step);
    return grid[static_cast<std::size_t>(std::clamp<long>(j, 0, trials - 1))];
  };
  std::vector<std::vector<double>> curves(first.size());
  std::vector<int> terms(first.size(), 0);

  // One span's cost curve over the trials, into curves[p]; false when depth alone cannot
  // register frames ia and ib.
  auto run_span = [&](std::size_t p, std::size_t ia, std::size_t ib, const core::FrameFeatures& a,
                      const cv::Mat& depth_a, const internal::DepthMaps& maps_a) {
    const core::FrameFeatures& b = features_at(ib);
    const core::FrameMatches m = features::MatchPair(a, b, odo.keyframe_match);
    const core::DepthImage depth_b_image = source.Depth(ib);
    const cv::Mat depth_b = internal::DepthView(depth_b_image);
    const internal::DepthMaps maps_b = loader.Build(depth_b);
    // The motion by depth alone, started from the features' RANSAC motion with the keypoints
    // lifted through `init`. None where depth does not fix every direction (a corridor's axis):
    // there the features would carry the trial pinhole's error into the motion.
    auto register_from = [&](const Trial& init) -> std::optional<core::Pose3> {
      std::vector<Eigen::Vector3d> ref, cur;
      for (const auto& x : m.matches) {
        const auto& ka = a.keypoints[x.query];
        const auto& kb = b.keypoints[x.train];
        const Eigen::Vector3f pa = init.lifter.Lift(depth_a, ka.u, ka.v, {ka.u, ka.v});
        const Eigen::Vector3f pb = init.lifter.Lift(depth_b, kb.u, kb.v, {kb.u, kb.v});
        if (!pa.allFinite() || !pb.allFinite()) continue;
        ref.push_back(pa.cast<double>());
        cur.push_back(pb.cast<double>());
      }
      const auto ransac = internal::EstimateRigidRansac(ref, cur, odo.ransac, focal * init.ratio,
                                                        odo.seed * 7919ULL + ia * 31ULL + ib);
      if (!ransac.ok) return std::nullopt;
      const auto icp = internal::RefineIcp(&maps_a, &maps_b, ransac.T_ref_cur, {}, odo.icp);
      if (!icp.ok) return std::nullopt;
      const Eigen::Matrix3d cov_t = icp.information.inverse().topLeftCorner<3, 3>();
      const double worst_sigma = std::sqrt(std::max(
          0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov_t).eigenvalues().maxCoeff()));
      if (!(worst_sigma <= o.max_translation_sigma)) return std::nullopt;
      return icp.T_ref_cur;
    };
    auto curve_for = [&](const core::Pose3& T_a_b, std::size_t stride) {
      std::vector<double> curve;
      for (std::size_t j = 0; j < grid.size(); j += stride) {
        curve.push_back(PairCost(grid[j], a, b, m, depth_a, depth_b, T_a_b, o.truncation));
      }
      return curve;
    };
    // Round 1 from the depth pinhole, on a coarse grid; round 2 from the pair's own round-1
    // ratio: ICP from a biased start lands slightly biased.
    const std::optional<core::Pose3> first_motion = register_from(nearest_trial(1.0));
    if (!first_motion) return false;
    constexpr std::size_t kCoarse = 4;
    const double own = CurveMinimum(curve_for(*first_motion, kCoarse), o.min_ratio, kCoarse * step);
    std::optional<core::Pose3> motion = first_motion;
    if (std::isfinite(own) && std::abs(own - 1.0) > step) {
      motion = register_from(nearest_trial(own));
    }
    if (!motion) return false;
    curves[p] = curve_for(*motion, 1);
    terms[p] = 2 * static_cast<int>(m.matches.size());
    return true;
  };
  // Rounds of pairs: each pair spans `gap` frames, or half of that, or a quarter, when depth
  // cannot register the longer span (a fast turn, too little overlap). In a round the pairs
  // are split over the cores by index; a pair's curve depends on that pair alone.
  std::vector<std::size_t> pending(first.size());
  for (std::size_t p = 0; p < first.size(); ++p) pending[p] = p;
  for (std::size_t g = gap, round = 0; g >= 1 && round < 3 && !pending.empty(); g /= 2, ++round) {
    std::vector<std::size_t> wanted;
    for (std::size_t p : pending) {
      wanted.push_back(first[p]);
      wanted.push_back(first[p] + g);
    }
    extract_frames(wanted);
    std::vector<char> done(pending.size(), 0);
    const int threads = std::max(1, std::min(static_cast<int>(std::thread::hardware_concurrency()),
                                             static_cast<int>(pending.size())));
    std::vector<std::thread> pool;
    std::vector<std::exception_ptr> errors(static_cast<std::size_t>(threads));
    for (int t = 0; t < threads; ++t) {
      pool.emplace_back([&, t]() {
        try {
          for (std::size_t j = static_cast<std::size_t>(t); j < pending.size(); j += threads) {
            const std::size_t p = pending[j], ia = first[p];
            const core::DepthImage depth_a_image = source.Depth(ia);
            const cv::Mat depth_a = internal::DepthView(depth_a_image);
            const internal::DepthMaps maps_a = loader.Build(depth_a);
            done[j] = run_span(p, ia, ia + g, features_at(ia), depth_a, maps_a);
          }
        } catch (...) {
          errors[static_cast<std::size_t>(t)] = std::current_exception();
        }
      });
    }
    for (auto& t : pool) t.join();
    for (const auto& e : errors) {
      if (e) std::rethrow_exception(e);
    }
    std::vector<std::size_t> left;
    for (std::size_t j = 0; j < pending.size(); ++j) {
      if (!done[j]) left.push_back(pending[j]);
    }
    pending = std::move(left);
  }
  const Combined combined = CombineCurves(curves, terms, o.min_ratio, step);
  const std::vector<std::size_t>& registered = combined.registered;
  const std::vector<std::size_t>& used = combined.used;
  out.residuals = combined.residuals;
  out.pairs = static_cast<int>(used.size());
  out.outliers = static_cast<int>(registered.size() - used.size());
  std::string line;
  if (out.pairs < o.min_pairs) {
    line = fmt::sprintf(
        "colour focal not estimated: %zu of %zu frame pairs fixed in every direction by "
        "depth alone, %d of them consistent, %d needed",
        registered.size(), first.size(), out.pairs, o.min_pairs);
    out.summary = line;
    hand_over();
    return out;
  }
  out.ratio = CurveMinimum(combined.total, o.min_ratio, step);
  if (!std::isfinite(out.ratio)) {
    out.ratio = 1.0;
    line = fmt::sprintf(
        "colour focal not estimated: the best ratio lies on the search range's edge "
        "[%.3f, %.3f]",
        o.min_ratio, o.max_ratio);
    out.summary = line;
    hand_over();
    return out;
  }
  out.sigma = combined.sigma;
  out.color = {k.fx * out.ratio, k.fy * out.ratio, k.cx, k.cy};
  const double change = std::abs(out.ratio - 1.0);
  const bool differs = change > o.min_change;
  const bool certain = out.sigma <= o.max_sigma && change > o.significance * out.sigma;
  out.applied = differs && certain;
  line = fmt::sprintf(
      "colour focal %.1f px = %.4f x the depth focal (+- %.4f, %d frame pairs, %d "
      "left out): %s",
      focal * out.ratio, out.ratio, out.sigma, out.pairs, out.outliers,
      out.applied ? "colour is not registered to depth; keypoints lifted through it"
      : !differs  ? "within the tolerance of the depth pinhole; one pinhole kept"
                  : "too uncertain; one pinhole kept");
  out.summary = line;
  hand_over();
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace headway::odometry
