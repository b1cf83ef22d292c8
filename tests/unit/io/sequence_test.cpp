#include "headway/io/sequence.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "headway/io/error.hpp"
#include "headway/io/sequence_frames.hpp"
#include "test_helpers.hpp"

namespace headway::io {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;
using testing::WriteText;

// A sequence folder whose images are empty files (ReadSequence checks existence only).
fs::path MakeSequence(const TempDir& dir, const std::string& name, const std::string& rgb,
                      const std::string& depth) {
  const fs::path root = dir / name;
  fs::create_directories(root / "rgb");
  fs::create_directories(root / "depth");
  WriteText(root / "rgb.txt", rgb);
  WriteText(root / "depth.txt", depth);
  for (const auto* list : {&rgb, &depth}) {
    std::istringstream in(*list);
    std::string stamp, path;
    while (in >> stamp >> path) WriteText(root / path, "");
  }
  return root;
}

TEST(Sequence, AssociatesWithinTwentyMilliseconds) {
  TempDir dir;
  const fs::path root = MakeSequence(dir, "rgbd_dataset_freiburg1_xyz",
                                     "# rgb\n1.000 rgb/a.png\n1.033 rgb/b.png\n1.066 rgb/c.png\n",
                                     "1.005 depth/a.png\n1.040 depth/b.png\n1.100 depth/c.png\n");
  const Sequence seq = ReadSequence(root);
  ASSERT_EQ(seq.frames.size(), 2u);  // 1.066 has no depth within 0.02 s (1.100 is 0.034 away)
  EXPECT_EQ(seq.frames[0].rgb.filename(), "a.png");
  EXPECT_EQ(seq.frames[1].depth.filename(), "b.png");
  EXPECT_DOUBLE_EQ(seq.camera.intrinsics.fx, 517.3);  // preset from the name
  EXPECT_FALSE(seq.groundtruth.has_value());
}

TEST(Sequence, AssociationsFileWinsAndCameraYamlIsRead) {
  TempDir dir;
  const fs::path root = MakeSequence(dir, "seq", "1.0 rgb/a.png\n", "1.5 depth/a.png\n");
  WriteText(root / "associations.txt", "1.0 rgb/a.png 1.5 depth/a.png\n");
  WriteText(root / "camera.yaml", "fx: 500\nfy: 501\ncx: 320\ncy: 240\ndepth_scale: 1000\n");
  const Sequence seq = ReadSequence(root);
  ASSERT_EQ(seq.frames.size(), 1u);
  EXPECT_DOUBLE_EQ(seq.frames[0].depth_stamp, 1.5);
  EXPECT_DOUBLE_EQ(seq.camera.intrinsics.fy, 501);
  EXPECT_DOUBLE_EQ(seq.camera.intrinsics.depth_scale, 1000);
  EXPECT_EQ(seq.camera_source, "camera.yaml");
}

TEST(Sequence, ClearErrors) {
  TempDir dir;
  // No camera.yaml and no TUM name.
  const fs::path plain = MakeSequence(dir, "seq", "1.0 rgb/a.png\n", "1.0 depth/a.png\n");
  EXPECT_THROW(ReadSequence(plain), DataError);
  // A listed image that does not exist.
  const fs::path missing = dir / "fr1_missing";
  fs::create_directories(missing);
  WriteText(missing / "rgb.txt", "1.0 rgb/none.png\n");
  WriteText(missing / "depth.txt", "1.0 depth/none.png\n");
  testing::ExpectErrorContaining<DataError>([&] { ReadSequence(missing); },
                                            "rgb.txt:1: image rgb/none.png does not exist");
  // Mismatched stamps: nothing associates.
  const fs::path apart = MakeSequence(dir, "fr1_apart", "1.0 rgb/a.png\n", "5.0 depth/a.png\n");
  EXPECT_THROW(ReadSequence(apart), DataError);
  // Empty lists.
  const fs::path empty = MakeSequence(dir, "fr1_empty", "# nothing\n", "");
  EXPECT_THROW(ReadSequence(empty), DataError);
  // Not a folder.
  EXPECT_THROW(ReadSequence(dir / "nope"), DataError);
}

TEST(CameraYaml, RoundTripAndUnknownKey) {
  TempDir dir;
  CameraConfig camera;
  camera.intrinsics = core::TumPreset(core::TumCamera::kFreiburg1);
  camera.mounting.T_body_camera =
      core::Pose3(Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX())),
                  Eigen::Vector3d(0, 0.5, 1.2));
  WriteCameraYaml(dir / "camera.yaml", camera);
  const CameraConfig back = ReadCameraYaml(dir / "camera.yaml");
  EXPECT_DOUBLE_EQ(back.intrinsics.fx, 517.3);
  EXPECT_DOUBLE_EQ(back.intrinsics.distortion[4], 1.1633);
  testing::ExpectPoseNear(back.mounting.T_body_camera, camera.mounting.T_body_camera, 1e-10, 1e-10);
  EXPECT_FALSE(back.intrinsics.color.has_value());
  // The colour camera's own pinhole (depth not registered to colour) survives a round trip.
  camera.intrinsics.color = core::Pinhole{525, 526, 319.5, 239.5};
  WriteCameraYaml(dir / "color.yaml", camera);
  const CameraConfig colored = ReadCameraYaml(dir / "color.yaml");
  ASSERT_TRUE(colored.intrinsics.color.has_value());
  EXPECT_DOUBLE_EQ(colored.intrinsics.color->fy, 526);
  EXPECT_DOUBLE_EQ(colored.intrinsics.color->cx, 319.5);
  WriteText(dir / "half.yaml", "fx: 1\nfy: 1\ncx: 1\ncy: 1\ncolor_fx: 525\n");
  testing::ExpectErrorContaining<DataError>([&] { ReadCameraYaml(dir / "half.yaml"); }, "color_fy");
  WriteText(dir / "bad.yaml", "fx: 1\nfy: 1\ncx: 1\ncy: 1\nfocal: 3\n");
  testing::ExpectErrorContaining<DataError>([&] { ReadCameraYaml(dir / "bad.yaml"); },
                                            "bad.yaml:5: unknown key 'focal'");
  WriteText(dir / "bad.yaml", "fx: 1\nfy: 1\ncx: 1\ncy: 1\nfx: 2\n");
  testing::ExpectErrorContaining<DataError>([&] { ReadCameraYaml(dir / "bad.yaml"); },
                                            "bad.yaml:5: duplicate key 'fx'");
  WriteText(dir / "bad.yaml", "fx: [1\n");
  EXPECT_THROW(ReadCameraYaml(dir / "bad.yaml"), DataError);
  WriteText(dir / "bad.yaml", "fx: one\nfy: 1\ncx: 1\ncy: 1\n");
  EXPECT_THROW(ReadCameraYaml(dir / "bad.yaml"), DataError);
  WriteText(dir / "bad.yaml", "fx: 1\nfy: 1\ncx: 1\ncy: 1\nT_body_camera: [0, 0, 0]\n");
  EXPECT_THROW(ReadCameraYaml(dir / "bad.yaml"), DataError);
  WriteText(dir / "bad.yaml", "");
  EXPECT_THROW(ReadCameraYaml(dir / "bad.yaml"), DataError);
}

TEST(Sequence, RealTumExcerpt) {
  HEADWAY_REQUIRE_DATA(root, "tum/rgbd_dataset_freiburg1_desk_excerpt9");
  const Sequence seq = ReadSequence(root);
  EXPECT_EQ(seq.frames.size(), 9u);
  EXPECT_DOUBLE_EQ(seq.camera.intrinsics.fx, 517.3);
  EXPECT_TRUE(seq.depth_registered);  // the TUM preset: depth registered to colour
  ASSERT_TRUE(seq.groundtruth.has_value());
  EXPECT_EQ(seq.groundtruth->size(), 2335u);
  for (const auto& f : seq.frames) EXPECT_LT(std::abs(f.rgb_stamp - f.depth_stamp), 0.02);
}

TEST(Sequence, Real7Scenes) {
  HEADWAY_REQUIRE_DATA(root, "rgbd/7scenes_0000_0599");
  const Sequence seq = ReadSequence(root);
  EXPECT_EQ(seq.frames.size(), 600u);
  EXPECT_DOUBLE_EQ(seq.camera.intrinsics.fx, 585.0);
  EXPECT_DOUBLE_EQ(seq.camera.intrinsics.depth_scale, 1000.0);
  EXPECT_FALSE(seq.depth_registered);  // one pinhole in camera.yaml: extract finds out
}

// The depth cache serves the decoded image, up to its budget, and the frames past the budget
// are decoded from their files as before.
TEST(DepthCache, ServesWhatTheFileHoldsWithinItsBudget) {
  HEADWAY_REQUIRE_DATA(root, "tum/rgbd_dataset_freiburg1_desk_excerpt9");
  const Sequence seq = ReadSequence(root);
  const SequenceFrames plain(seq);
  const std::size_t frame_bytes = 640 * 480 * sizeof(std::uint16_t);
  DepthCache cache(3 * frame_bytes + 1);  // room for three frames
  const SequenceFrames cached(seq, &cache);
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t i = 0; i < seq.frames.size(); ++i) {
      const core::DepthImage a = plain.Depth(i), b = cached.Depth(i);
      ASSERT_EQ(a.width, b.width);
      ASSERT_EQ(a.height, b.height);
      ASSERT_EQ(a.data, b.data) << "frame " << i << ", pass " << pass;
    }
  }
  EXPECT_EQ(cache.bytes(), 3 * frame_bytes);
  EXPECT_EQ(cache.hits(), 3u);  // the second pass's first three frames
}

// Images held across chunks (64 MB each): the ones offered first are served unchanged after
// later ones opened new chunks, an image larger than a chunk gets one of its own, and what does
// not fit the budget is not held.
TEST(DepthCache, HoldsImagesAcrossChunks) {
  auto image = [](int w, int h, std::uint16_t seed) {
    core::DepthImage d(w, h);
    for (std::size_t k = 0; k < d.data.size(); ++k) {
      d.data[k] = static_cast<std::uint16_t>(seed * 7919u + k * 31u);
    }
    return d;
  };
  const std::vector<core::DepthImage> images = {image(4000, 3000, 1), image(4000, 3000, 2),
                                                image(4000, 3000, 3), image(6000, 5500, 4)};
  std::size_t total = 0;
  for (const auto& d : images) total += d.data.size() * sizeof(std::uint16_t);
  DepthCache cache(total);
  for (std::size_t i = 0; i < images.size(); ++i) {
    cache.Offer("frame" + std::to_string(i), images[i]);
  }
  cache.Offer("one more", image(10, 10, 5));  // past the budget
  EXPECT_EQ(cache.bytes(), total);
  core::DepthImage out;
  EXPECT_FALSE(cache.Find("one more", out));
  for (std::size_t i = 0; i < images.size(); ++i) {
    ASSERT_TRUE(cache.Find("frame" + std::to_string(i), out)) << i;
    EXPECT_EQ(out.width, images[i].width);
    EXPECT_EQ(out.height, images[i].height);
    EXPECT_TRUE(out.data == images[i].data) << "image " << i;
  }
  EXPECT_EQ(cache.hits(), images.size());
}

}  // namespace
}  // namespace headway::io
