#include "headway/core/camera.hpp"

#include <gtest/gtest.h>

namespace headway::core {
namespace {

TEST(Camera, TumPresetsFromFolderNames) {
  const auto fr1 = TumPresetFromName("/data/rgbd_dataset_freiburg1_desk_excerpt9");
  ASSERT_TRUE(fr1.has_value());
  EXPECT_DOUBLE_EQ(fr1->fx, 517.3);
  EXPECT_DOUBLE_EQ(fr1->cy, 255.3);
  EXPECT_DOUBLE_EQ(fr1->distortion[0], 0.2624);
  EXPECT_DOUBLE_EQ(fr1->distortion[4], 1.1633);
  EXPECT_DOUBLE_EQ(fr1->depth_scale, 5000.0);
  const auto fr2 = TumPresetFromName("rgbd_dataset_freiburg2_xyz");
  ASSERT_TRUE(fr2.has_value());
  EXPECT_DOUBLE_EQ(fr2->fx, 520.9);
  EXPECT_DOUBLE_EQ(fr2->distortion[3], -0.0001);
  const auto fr3 = TumPresetFromName("/x/fr3_office");
  ASSERT_TRUE(fr3.has_value());
  EXPECT_FALSE(fr3->HasDistortion());
  EXPECT_FALSE(TumPresetFromName("/data/7scenes_0000_0599").has_value());
  EXPECT_FALSE(TumPresetFromName("/data/freiburg-079").has_value());
}

TEST(Camera, Validation) {
  CameraIntrinsics k = TumPreset(TumCamera::kFreiburg3);
  std::string why;
  EXPECT_TRUE(k.IsValid(&why));
  k.fx = 0;
  EXPECT_FALSE(k.IsValid(&why));
  EXPECT_NE(why.find("fx"), std::string::npos);
  k = TumPreset(TumCamera::kFreiburg3);
  k.depth_scale = -1;
  EXPECT_FALSE(k.IsValid(&why));
}

}  // namespace
}  // namespace headway::core
