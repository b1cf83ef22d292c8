#include "test_helpers.hpp"

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace headway::testing {
namespace fs = std::filesystem;

void ExpectPoseNear(const core::Pose3& a, const core::Pose3& b, double trans_tol, double rot_tol) {
  EXPECT_LE((a.translation() - b.translation()).norm(), trans_tol)
      << "translations " << a.translation().transpose() << " vs " << b.translation().transpose();
  EXPECT_LE((a.Inverse() * b).Angle(), rot_tol)
      << "rotation differs by " << (a.Inverse() * b).Angle() << " rad";
}

std::optional<fs::path> DataRoot() {
  fs::path root;
  if (const char* env = std::getenv("HEADWAY_DATA"); env != nullptr && *env != '\0') {
    root = env;
  } else {
    root = fs::path(HEADWAY_SOURCE_DIR) / ".." / "shared" / "data";
  }
  std::error_code ec;
  if (!fs::is_directory(root, ec)) return std::nullopt;
  return fs::canonical(root);
}

std::optional<fs::path> DataPath(const std::string& relative) {
  const auto root = DataRoot();
  if (!root) return std::nullopt;
  const fs::path p = *root / relative;
  std::error_code ec;
  if (!fs::exists(p, ec)) return std::nullopt;
  return p;
}

TempDir::TempDir() {
  static std::atomic<int> counter{0};
  path_ = fs::temp_directory_path() /
          ("headway_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  fs::remove_all(path_);
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

void WriteText(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
}

std::string ReadText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

core::Trajectory MakeTrajectory(std::size_t n, double rate, double t0) {
  core::Trajectory t;
  for (std::size_t i = 0; i < n; ++i) {
    const double s = static_cast<double>(i) / rate;
    const Eigen::Vector3d p(std::cos(0.3 * s) * 2.0, std::sin(0.2 * s) * 1.5, 0.1 * s);
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.25 * s, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(0.1 * std::sin(s), Eigen::Vector3d::UnitX()));
    t.Add(t0 + s, core::Pose3(q, p));
  }
  return t;
}

}  // namespace headway::testing
