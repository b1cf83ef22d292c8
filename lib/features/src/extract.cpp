#include "headway/features/extract.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <thread>

#include "frame_pool.hpp"
#include "headway/core/error.hpp"
#include "headway/core/options.hpp"
#include "headway/features/lift.hpp"

namespace headway::features {
namespace {

// Keeps the strongest keypoints of each grid cell (its share of `wanted`), then fills up with
// the strongest of the rest; ties broken by position so the choice is deterministic.
std::vector<cv::KeyPoint> Bucket(std::vector<cv::KeyPoint> kps, const cv::Size& size,
                                 const ExtractOptions& o) {
  const auto wanted = static_cast<std::size_t>(o.features);
  auto stronger = [](const cv::KeyPoint& a, const cv::KeyPoint& b) {
    if (a.response != b.response) return a.response > b.response;
    if (a.pt.y != b.pt.y) return a.pt.y < b.pt.y;
    if (a.pt.x != b.pt.x) return a.pt.x < b.pt.x;
    return a.octave < b.octave;
  };
  std::sort(kps.begin(), kps.end(), stronger);
  if (kps.size() <= wanted) return kps;
  const int cells = o.grid_cols * o.grid_rows;
  const std::size_t quota = std::max<std::size_t>(1, wanted / static_cast<std::size_t>(cells));
  std::vector<std::size_t> used(static_cast<std::size_t>(cells), 0);
  std::vector<cv::KeyPoint> kept, rest;
  kept.reserve(wanted);
  for (const auto& k : kps) {
    const int cx = std::min(o.grid_cols - 1, static_cast<int>(k.pt.x * o.grid_cols / size.width));
    const int cy = std::min(o.grid_rows - 1, static_cast<int>(k.pt.y * o.grid_rows / size.height));
    auto& n = used[static_cast<std::size_t>(cy * o.grid_cols + cx)];
    if (n < quota && kept.size() < wanted) {
      ++n;
      kept.push_back(k);
    } else {
      rest.push_back(k);
    }
  }
  for (const auto& k : rest) {
    if (kept.size() >= wanted) break;
    kept.push_back(k);
  }
  std::sort(kept.begin(), kept.end(), stronger);
  return kept;
}

// The colour image's camera matrix (one distortion model serves both images).
cv::Matx33d ColorMatrix(const core::CameraIntrinsics& k) {
  const core::Pinhole c = k.color ? *k.color : core::Pinhole{k.fx, k.fy, k.cx, k.cy};
  return {c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1};
}

class FrameExtractor {
 public:
  FrameExtractor(const core::CameraIntrinsics& k, const ExtractOptions& o)
      : k_(k),
        o_(o),
        K_(ColorMatrix(k)),
        dist_(k.distortion.begin(), k.distortion.end()),
        orb_(cv::ORB::create(static_cast<int>(o.features * o.oversample),
                             static_cast<float>(o.scale), o.levels, o.edge_threshold, 0, 2,
                             cv::ORB::HARRIS_SCORE, 31, o.fast_threshold)),
        weak_orb_(cv::ORB::create(static_cast<int>(o.features * o.oversample),
                                  static_cast<float>(o.scale), o.levels, o.edge_threshold, 0, 2,
                                  cv::ORB::HARRIS_SCORE, 31, o.min_fast_threshold)),
        lifter_(k, o) {}

  // `detected` (optional): the keypoints' detected pixels, as Relift takes them.
  core::FrameFeatures Extract(const core::RgbdFrames& source, std::size_t i,
                              std::vector<Eigen::Vector2f>* detected = nullptr) const {
    const core::GrayImage gray_image = source.Gray(i);
    const core::DepthImage depth_image = source.Depth(i);
    // Headers on the images' data.
    const cv::Mat gray(gray_image.height, gray_image.width, CV_8UC1,
                       const_cast<std::uint8_t*>(gray_image.data.data()));
    const cv::Mat depth(depth_image.height, depth_image.width, CV_16UC1,
                        const_cast<std::uint16_t*>(depth_image.data.data()));
    if (depth.size() != gray.size()) {
      throw core::DataError(source.DepthName(i), "", "depth and colour images differ in size");
    }
    if (k_.size_given && (gray.cols != k_.width || gray.rows != k_.height)) {
      throw core::DataError(source.ColorName(i), "",
                            "the image is " + std::to_string(gray.cols) + "x" +
                                std::to_string(gray.rows) + " pixels, camera.yaml says " +
                                std::to_string(k_.width) + "x" + std::to_string(k_.height));
    }
    std::vector<cv::KeyPoint> kps;
    orb_->detect(gray, kps);
    if (kps.size() < static_cast<std::size_t>(o_.features) * 2 &&
        o_.min_fast_threshold < o_.fast_threshold) {
      // Dim or dusty frames: candidates from a lower FAST threshold fill up (ORB-SLAM's idea),
      // ranked after the strong ones.
      std::vector<cv::KeyPoint> weak;
      weak_orb_->detect(gray, weak);
      float floor = 0.0f;
      for (const auto& k : kps) floor = std::min(floor, k.response);
      for (auto& k : weak) k.response = floor - 1e-6f + 1e-9f * k.response;
      kps.insert(kps.end(), weak.begin(), weak.end());
      cv::KeyPointsFilter::removeDuplicated(kps);
    }
    kps = Bucket(std::move(kps), gray.size(), o_);
    cv::Mat descriptors;
    orb_->compute(gray, kps, descriptors);

    core::FrameFeatures out;
    out.frame = static_cast<std::uint32_t>(i);
    out.stamp = source.Stamp(i);
    if (kps.empty()) return out;
    std::vector<cv::Point2f> raw;
    out.keypoints.resize(kps.size());
    for (std::size_t i = 0; i < kps.size(); ++i) {
      auto& kp = out.keypoints[i];
      raw.push_back(kps[i].pt);
      kp.octave = kps[i].octave;
      kp.angle = kps[i].angle;
      kp.response = kps[i].response;
      std::copy_n(descriptors.ptr<std::uint8_t>(static_cast<int>(i)), 32, kp.descriptor.begin());
    }
    Place(raw, depth, out.keypoints);
    if (detected) {
      detected->clear();
      for (const auto& p : raw) detected->emplace_back(p.x, p.y);
    }
    return out;
  }

  // The keypoints detected at `raw` (distorted colour pixels, in order): undistorted through the
  // colour pinhole and lifted with `depth`.
  void Place(const std::vector<cv::Point2f>& raw, const cv::Mat& depth,
             std::vector<core::Keypoint>& kps) const {
    if (raw.empty()) return;
    std::vector<cv::Point2f> undistorted;
    if (k_.HasDistortion()) {
      cv::undistortPoints(raw, undistorted, K_, dist_, cv::noArray(), K_);
    } else {
      undistorted = raw;
    }
    for (std::size_t i = 0; i < kps.size(); ++i) {
      kps[i].u = undistorted[i].x;
      kps[i].v = undistorted[i].y;
      kps[i].point = lifter_.Lift(depth, kps[i].u, kps[i].v, raw[i]);
    }
  }

 private:
  core::CameraIntrinsics k_;
  ExtractOptions o_;
  cv::Matx33d K_;
  std::vector<double> dist_;
  cv::Ptr<cv::ORB> orb_;
  cv::Ptr<cv::ORB> weak_orb_;
  KeypointLifter lifter_;
};

}  // namespace

bool ExtractOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* msg) {
    if (why) *why = msg;
    return false;
  };
  if (features < 10 || features > 100000) return fail("extract.features in [10, 100000]");
  if (levels < 1 || levels > 16) return fail("extract.levels in [1, 16]");
  if (!(scale > 1.0 && scale <= 2.0)) return fail("extract.scale in (1, 2]");
  if (fast_threshold < 1 || min_fast_threshold < 1 || edge_threshold < 3) {
    return fail("extract thresholds too small");
  }
  if (grid_cols < 1 || grid_rows < 1) return fail("extract.grid_cols/grid_rows >= 1");
  if (!(oversample >= 1.0)) return fail("extract.oversample >= 1");
  if (depth_window < 0 || depth_window > 10) return fail("extract.depth_window in [0, 10]");
  if (!(min_depth >= 0 && max_depth > min_depth))
    return fail("extract: 0 <= min_depth < max_depth");
  if (threads < 0) return fail("extract.threads >= 0");
  const ColorCalibrationOptions& c = color_calibration;
  if (c.pairs < 1 || c.min_pairs < 1 || !(c.gap_seconds > 0)) {
    return fail("extract.color_calibration: pairs, min_pairs >= 1, gap_seconds > 0");
  }
  if (!(c.min_ratio > 0 && c.max_ratio > c.min_ratio && c.truncation > 0 && c.min_change >= 0 &&
        c.significance >= 0 && c.max_sigma > 0 && c.max_translation_sigma > 0)) {
    return fail(
        "extract.color_calibration: 0 < min_ratio < max_ratio, truncation > 0, "
        "min_change >= 0, significance >= 0, max_sigma > 0, max_translation_sigma > 0");
  }
  return true;
}

ExtractResult ExtractFeatures(const core::RgbdFrames& source, const core::CameraIntrinsics& camera,
                              const ExtractOptions& options, const core::ProgressFn& progress,
                              std::vector<core::FrameFeatures> known, bool keep_detected) {
  core::RequireValid(options);
  const auto start = std::chrono::steady_clock::now();
  ExtractResult result;
  result.frames.resize(source.size());
  if (keep_detected) result.detected.resize(source.size());
  std::vector<bool> have(source.size(), false);
  for (auto& f : known) {
    if (f.frame >= source.size() || have[f.frame]) {
      throw std::invalid_argument("ExtractFeatures: known features name a frame twice or none");
    }
    have[f.frame] = true;
    result.frames[f.frame] = std::move(f);
  }
  const int threads = internal::WorkerThreads(options.threads);
  result.threads = threads;
  // OpenCV's own parallelism would fight the frame workers; results do not depend on it.
  const int cv_threads = cv::getNumThreads();
  cv::setNumThreads(1);
  std::atomic<std::size_t> done{
      static_cast<std::size_t>(std::count(have.begin(), have.end(), true))};
  try {
    internal::ForEachFrame(source.size(), threads, [&]() {
      // One ORB per thread.
      return [&, extractor = FrameExtractor(camera, options)](std::size_t i) {
        if (!have[i]) {
          result.frames[i] =
              extractor.Extract(source, i, keep_detected ? &result.detected[i] : nullptr);
        }
        if (progress) progress(++done, source.size());
      };
    });
  } catch (...) {
    cv::setNumThreads(cv_threads);
    throw;
  }
  cv::setNumThreads(cv_threads);
  for (const auto& f : result.frames) {
    result.keypoints += f.keypoints.size();
    for (const auto& k : f.keypoints) result.with_depth += std::isfinite(k.point.z());
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

std::vector<core::FrameFeatures> Relift(const core::RgbdFrames& source,
                                        const core::CameraIntrinsics& camera,
                                        const ExtractOptions& options,
                                        std::vector<core::FrameFeatures> frames,
                                        const std::vector<std::vector<Eigen::Vector2f>>& detected) {
  if (detected.size() != frames.size()) {
    throw std::invalid_argument("Relift: one list of detected pixels per frame");
  }
  const FrameExtractor extractor(camera, options);  // its lifter's maps, built once
  for (std::size_t f = 0; f < frames.size(); ++f) {
    core::FrameFeatures& features = frames[f];
    if (detected[f].size() != features.keypoints.size()) {
      throw std::invalid_argument("Relift: one detected pixel per keypoint");
    }
    if (features.frame >= source.size()) throw std::invalid_argument("Relift: no such frame");
    const core::DepthImage depth_image = source.Depth(features.frame);
    const cv::Mat depth(depth_image.height, depth_image.width, CV_16UC1,
                        const_cast<std::uint16_t*>(depth_image.data.data()));
    std::vector<cv::Point2f> raw;
    for (const auto& p : detected[f]) raw.emplace_back(p.x(), p.y());
    extractor.Place(raw, depth, features.keypoints);
  }
  return frames;
}

}  // namespace headway::features
