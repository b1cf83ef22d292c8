#pragma once
// ORB features of a frame and the matches between two frames (the contents of .hwf / .hwm).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace headway::core {

using Descriptor = std::array<std::uint8_t, 32>;  // 256-bit ORB descriptor

struct Keypoint {
  float u = 0.0f, v = 0.0f;  // undistorted pixel coordinates
  std::int32_t octave = 0;   // pyramid level
  float angle = 0.0f;        // degrees, as cv::KeyPoint
  float response = 0.0f;
  Descriptor descriptor{};
  Eigen::Vector3f point{0, 0, 0};  // metres in the camera frame; NaN where depth is missing
};

struct FrameFeatures {
  std::uint32_t frame = 0;  // index in the sequence's associated frame list
  double stamp = 0.0;       // colour image stamp, seconds
  std::vector<Keypoint> keypoints;
};

struct Match {
  std::uint32_t query = 0;     // keypoint index in the first frame
  std::uint32_t train = 0;     // keypoint index in the second frame
  std::uint32_t distance = 0;  // Hamming distance, bits
};

struct FrameMatches {
  std::uint32_t frame_a = 0;  // earlier frame
  std::uint32_t frame_b = 0;  // later frame
  std::vector<Match> matches;
};

}  // namespace headway::core
