#include "headway/features/match.hpp"

#include <algorithm>
#include <atomic>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <stdexcept>
#include <thread>

namespace headway::features {
namespace {

cv::Mat Descriptors(const core::FrameFeatures& f) {
  cv::Mat d(static_cast<int>(f.keypoints.size()), 32, CV_8U);
  for (std::size_t i = 0; i < f.keypoints.size(); ++i) {
    std::copy(f.keypoints[i].descriptor.begin(), f.keypoints[i].descriptor.end(),
              d.ptr<std::uint8_t>(static_cast<int>(i)));
  }
  return d;
}

}  // namespace

bool MatchOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* msg) {
    if (why) *why = msg;
    return false;
  };
  if (window < 1 || window > 100) return fail("match.window in [1, 100]");
  if (!(min_factor >= 1.0)) return fail("match.min_factor >= 1");
  if (distance_floor < 0 || distance_floor > 256) return fail("match.distance_floor in [0, 256]");
  if (!(ratio >= 0.0 && ratio < 1.0)) return fail("match.ratio in [0, 1)");
  if (threads < 0) return fail("match.threads >= 0");
  return true;
}

core::FrameMatches MatchPair(const core::FrameFeatures& a, const core::FrameFeatures& b,
                             const MatchOptions& o) {
  core::FrameMatches out;
  out.frame_a = a.frame;
  out.frame_b = b.frame;
  if (a.keypoints.empty() || b.keypoints.empty()) return out;
  const cv::Mat da = Descriptors(a), db = Descriptors(b);
  std::vector<cv::DMatch> matches;
  if (o.ratio > 0.0) {
    cv::BFMatcher matcher(cv::NORM_HAMMING, false);
    std::vector<std::vector<cv::DMatch>> ab, ba;
    matcher.knnMatch(da, db, ab, 2);
    if (o.cross_check) matcher.knnMatch(db, da, ba, 1);
    for (const auto& m : ab) {
      if (m.empty()) continue;
      if (m.size() == 2 && m[0].distance >= o.ratio * m[1].distance) continue;
      if (o.cross_check &&
          (ba[static_cast<std::size_t>(m[0].trainIdx)].empty() ||
           ba[static_cast<std::size_t>(m[0].trainIdx)][0].trainIdx != m[0].queryIdx)) {
        continue;
      }
      matches.push_back(m[0]);
    }
  } else {
    cv::BFMatcher matcher(cv::NORM_HAMMING, o.cross_check);
    matcher.match(da, db, matches);
  }
  if (matches.empty()) return out;
  float min_distance = matches[0].distance;
  for (const auto& m : matches) min_distance = std::min(min_distance, m.distance);
  // The paper's filter: a match is kept when its distance is under twice the minimum distance,
  // with a floor so that a single near-perfect match does not reject everything.
  const double limit = std::max(o.min_factor * min_distance, static_cast<double>(o.distance_floor));
  for (const auto& m : matches) {
    if (m.distance < limit) {
      out.matches.push_back({static_cast<std::uint32_t>(m.queryIdx),
                             static_cast<std::uint32_t>(m.trainIdx),
                             static_cast<std::uint32_t>(std::lround(m.distance))});
    }
  }
  std::sort(out.matches.begin(), out.matches.end(),
            [](const core::Match& x, const core::Match& y) { return x.query < y.query; });
  return out;
}

std::vector<core::FrameMatches> MatchSequence(const std::vector<core::FrameFeatures>& frames,
                                              const MatchOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument(why);
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t k = 1; k < frames.size(); ++k) {
    const std::size_t first = k > static_cast<std::size_t>(o.window) ? k - o.window : 0;
    for (std::size_t j = first; j < k; ++j) pairs.emplace_back(j, k);
  }
  std::vector<core::FrameMatches> out(pairs.size());
  const int threads = o.threads > 0
                          ? o.threads
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const int cv_threads = cv::getNumThreads();
  cv::setNumThreads(1);
  std::atomic<std::size_t> next{0};
  auto worker = [&]() {
    for (std::size_t i = next++; i < pairs.size(); i = next++) {
      out[i] = MatchPair(frames[pairs[i].first], frames[pairs[i].second], o);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  cv::setNumThreads(cv_threads);
  return out;
}

}  // namespace headway::features
