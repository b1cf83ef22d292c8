#pragma once
// Helpers shared by the tests: pose comparisons, the data folder, scratch folders, small files.

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "headway/core/pose.hpp"
#include "headway/core/trajectory.hpp"

namespace headway::testing {

// Asserts that two poses agree to `trans_tol` metres and `rot_tol` radians.
void ExpectPoseNear(const core::Pose3& a, const core::Pose3& b, double trans_tol = 1e-9,
                    double rot_tol = 1e-9);

// The real-data folder: $HEADWAY_DATA, else ../shared/data beside the source tree; nullopt when
// it does not exist.
std::optional<std::filesystem::path> DataRoot();
// A file or folder under the data root; nullopt when absent.
std::optional<std::filesystem::path> DataPath(const std::string& relative);

// Skips the current test with a clear message when a data path is absent.
#define HEADWAY_REQUIRE_DATA(var, relative)                          \
  const auto var##_opt = ::headway::testing::DataPath(relative);     \
  if (!var##_opt)                                                    \
    GTEST_SKIP() << "real data not found: " << (relative)            \
                 << " (set HEADWAY_DATA to the shared data folder)"; \
  const std::filesystem::path var = *var##_opt

// A fresh empty folder removed when the object goes out of scope.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// Asserts that `read` throws an `Error` whose message contains `part`.
template <typename Error>
void ExpectErrorContaining(const std::function<void()>& read, const std::string& part) {
  try {
    read();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos)
        << "message '" << e.what() << "' lacks '" << part << "'";
    return;
  }
  ADD_FAILURE() << "no error; expected one containing '" << part << "'";
}

void WriteText(const std::filesystem::path& file, const std::string& text);
std::string ReadText(const std::filesystem::path& file);

// A smooth synthetic trajectory of `n` poses at `rate` Hz (metres, radians).
core::Trajectory MakeTrajectory(std::size_t n, double rate = 30.0, double t0 = 100.0);

}  // namespace headway::testing
