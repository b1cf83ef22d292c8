#include "render.hpp"

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <random>

namespace headway::sim::internal {

std::vector<Eigen::Vector3f> PixelRays(const core::CameraIntrinsics& k) {
  std::vector<cv::Point2f> pixels;
  pixels.reserve(static_cast<std::size_t>(k.width) * static_cast<std::size_t>(k.height));
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u)
      pixels.emplace_back(static_cast<float>(u), static_cast<float>(v));
  }
  const cv::Matx33d K(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  const std::vector<double> dist(k.distortion.begin(), k.distortion.end());
  std::vector<cv::Point2f> normalised;
  // Many iterations: the freiburg1 model has a large k3 and the corners need them to converge.
  cv::undistortPoints(pixels, normalised, K, dist, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 1e-9));
  std::vector<Eigen::Vector3f> rays;
  rays.reserve(normalised.size());
  for (const auto& p : normalised) rays.push_back(Eigen::Vector3f(p.x, p.y, 1.0f).normalized());
  return rays;
}

namespace {

// A fast, seedable generator for per-pixel noise (SplitMix64).
class PixelRng {
 public:
  explicit PixelRng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t Next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  float Uniform() { return static_cast<float>(Next() >> 40) / 16777216.0f; }
  // Standard normal from a fixed table of 65536 samples.
  float Gauss() {
    static const std::vector<float> kTable = [] {
      std::mt19937_64 rng(20261212);
      std::normal_distribution<float> n(0.0f, 1.0f);
      std::vector<float> t(65536);
      for (auto& v : t) v = n(rng);
      return t;
    }();
    return kTable[Next() >> 48];
  }

 private:
  std::uint64_t state_;
};

}  // namespace

RenderedFrame RenderFrame(const RenderContext& ctx, VisibilityBuffer& visibility,
                          const core::Pose3& T_W_camera, std::uint64_t seed) {
  const auto& cam = ctx.camera;
  const auto& copt = ctx.camera_options;
  const auto& light = ctx.lighting;
  RenderedFrame frame{cv::Mat(cam.height, cam.width, CV_8UC3),
                      cv::Mat(cam.height, cam.width, CV_16UC1)};
  const Eigen::Matrix3f R = T_W_camera.RotationMatrix().cast<float>();
  const Eigen::Vector3f origin = T_W_camera.translation().cast<float>();
  // Two lamps beside the camera, pointing along its axis.
  const Eigen::Vector3f lamps[2] = {origin + R * Eigen::Vector3f(-0.6f, -0.2f, 0.0f),
                                    origin + R * Eigen::Vector3f(0.6f, -0.2f, 0.0f)};
  const Eigen::Vector3f axis = R.col(2);
  const float cos_grazing = static_cast<float>(std::cos(copt.grazing * M_PI / 180.0));
  const float dust = static_cast<float>(light.dust);
  const float haze = static_cast<float>(0.05 * light.lamp_power / 6.0);
  PixelRng rng(seed);
  // Gamma 2.2 through a table.
  static const std::vector<std::uint8_t> kGamma = [] {
    std::vector<std::uint8_t> t(4096);
    for (int i = 0; i < 4096; ++i) {
      t[i] = static_cast<std::uint8_t>(std::lround(255.0 * std::pow(i / 4095.0, 1.0 / 2.2)));
    }
    return t;
  }();
  const float max_cast = 40.0f;
  const float noise = static_cast<float>(light.noise);
  visibility.Render(ctx.scene, R, origin, max_cast);
  std::uint32_t candidates[9];
  for (int v = 0; v < cam.height; ++v) {
    auto* colour_row = frame.colour.ptr<cv::Vec3b>(v);
    auto* depth_row = frame.depth.ptr<std::uint16_t>(v);
    for (int u = 0; u < cam.width; ++u) {
      const std::size_t pixel = static_cast<std::size_t>(v) * cam.width + u;
      const Eigen::Vector3f& ray_c = ctx.rays[pixel];
      const Eigen::Vector3f dir = R * ray_c;
      const int n_candidates = visibility.Candidates(pixel, candidates);
      // No candidate around the pixel: nothing lies within max_cast along it (a triangle would
      // have to be smaller than a grid cell to slip between the 3 x 3 samples).
      std::optional<Hit> hit;
      if (n_candidates > 0) {
        hit = ctx.scene.CastAgainst(candidates, n_candidates, origin, dir, max_cast);
        if (!hit) hit = ctx.scene.Cast(origin, dir, max_cast);
      }
      Eigen::Vector3f radiance = Eigen::Vector3f::Zero();
      std::uint16_t depth = 0;
      if (hit) {
        const Eigen::Vector3f p = origin + hit->distance * dir;
        Eigen::Vector3f n = ctx.scene.Normal(hit->triangle);
        if (n.dot(dir) > 0) n = -n;
        const Material m = ctx.scene.triangles()[hit->triangle].material;
        const Eigen::Vector3f albedo = ctx.texturer.Albedo(m, p);
        float irradiance = static_cast<float>(light.ambient);
        for (const auto& lamp : lamps) {
          Eigen::Vector3f l = lamp - p;
          const float d2 = l.squaredNorm();
          l /= std::sqrt(d2);
          const float spot = std::max(0.0f, -l.dot(axis));
          irradiance += static_cast<float>(light.lamp_power) * spot * spot *
                        std::max(0.0f, n.dot(l)) / (d2 + 0.3f);
        }
        radiance = albedo * irradiance * static_cast<float>(light.exposure);
        if (dust > 0) {
          const float keep = std::exp(-dust * hit->distance);
          radiance = radiance * keep + Eigen::Vector3f::Constant(haze * (1.0f - keep));
        }
        const float z = hit->distance * ray_c.z();
        const bool grazing = std::abs(n.dot(dir)) < cos_grazing;
        if (z >= copt.min_depth && z <= copt.max_depth && !grazing &&
            rng.Uniform() >= copt.dropout) {
          const float sigma = static_cast<float>(copt.depth_noise) * z * z;
          const float noisy = z + sigma * rng.Gauss();
          const double value = std::round(noisy * cam.depth_scale);
          depth = static_cast<std::uint16_t>(std::max(1.0, std::min(65535.0, value)));
        }
      }
      depth_row[u] = depth;
      cv::Vec3b& px = colour_row[u];
      for (int c = 0; c < 3; ++c) {
        // BGR order; noise in grey levels after the gamma.
        const float lin = std::min(1.0f, std::max(0.0f, radiance[2 - c]));
        const float g = kGamma[static_cast<std::size_t>(lin * 4095.0f)] + noise * rng.Gauss();
        px[c] = static_cast<std::uint8_t>(std::min(255.0f, std::max(0.0f, std::round(g))));
      }
    }
  }
  return frame;
}

core::LaserScan ScanLaser(const Scene& scene, const LaserOptions& o, const core::Pose3& T_W_laser,
                          double stamp, std::uint64_t seed) {
  core::LaserScan scan;
  scan.stamp = stamp;
  const double fov = o.fov * M_PI / 180.0, step = o.resolution * M_PI / 180.0;
  const int n = static_cast<int>(std::lround(fov / step)) + 1;
  scan.angle_min = -fov / 2.0;
  scan.angle_increment = step;
  scan.range_min = o.min_range;
  scan.range_max = o.max_range;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, o.noise);
  const Eigen::Matrix3f R = T_W_laser.RotationMatrix().cast<float>();
  const Eigen::Vector3f origin = T_W_laser.translation().cast<float>();
  for (int i = 0; i < n; ++i) {
    const double a = scan.Angle(static_cast<std::size_t>(i));
    const Eigen::Vector3f dir =
        R * Eigen::Vector3f(static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a)), 0.0f);
    const auto hit = scene.Cast(origin, dir, static_cast<float>(o.max_range));
    const double noise = gauss(rng);  // drawn for every beam so the sequence is fixed
    double r = o.max_range;
    if (hit) r = std::min(o.max_range, std::max(o.min_range, hit->distance + noise));
    scan.ranges.push_back(static_cast<float>(r));
  }
  return scan;
}

}  // namespace headway::sim::internal
