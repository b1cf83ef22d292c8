#include "headway/io/manifest.hpp"

#include <gtest/gtest.h>

#include "headway/io/error.hpp"
#include "test_helpers.hpp"

namespace headway::io {
namespace {

using testing::TempDir;

TEST(Manifest, RoundTrip) {
  TempDir dir;
  Manifest m;
  m.sequence = "/data/rgbd_dataset_freiburg1_desk";
  m.camera.intrinsics = core::TumPreset(core::TumCamera::kFreiburg1);
  StageRecord extract;
  extract.options = {{"features", "1000"}, {"levels", "8"}};
  testing::WriteText(dir / "input.txt", "abc");
  extract.inputs = {{"rgb.txt", FileChecksum(dir / "input.txt")}};
  extract.outputs = {"features.hwf"};
  extract.finished = UtcNow();
  m.stages["extract"] = extract;
  WriteManifest(dir.path(), m);
  const Manifest back = ReadManifest(dir.path());
  EXPECT_EQ(back.sequence, m.sequence);
  EXPECT_DOUBLE_EQ(back.camera.intrinsics.cx, 318.6);
  ASSERT_EQ(back.stages.count("extract"), 1u);
  EXPECT_EQ(back.stages.at("extract").options.at("features"), "1000");
  EXPECT_EQ(back.stages.at("extract").inputs.at("rgb.txt"), extract.inputs.at("rgb.txt"));
  EXPECT_EQ(back.stages.at("extract").outputs, extract.outputs);
}

TEST(Manifest, ChecksumChangesWithContent) {
  TempDir dir;
  testing::WriteText(dir / "a", "hello");
  const std::string a = FileChecksum(dir / "a");
  EXPECT_EQ(a, "3610a686-5");  // CRC-32 of "hello"
  testing::WriteText(dir / "a", "hellp");
  EXPECT_NE(FileChecksum(dir / "a"), a);
  // A file renamed over it with the same size and modification time (as outputs are replaced):
  // another inode, so computed again.
  const std::string b = FileChecksum(dir / "a");
  testing::WriteText(dir / "b", "hellq");
  const auto when = std::filesystem::last_write_time(dir / "a");
  std::filesystem::last_write_time(dir / "b", when);
  std::filesystem::rename(dir / "b", dir / "a");
  ASSERT_EQ(std::filesystem::last_write_time(dir / "a"), when);
  EXPECT_NE(FileChecksum(dir / "a"), b);
  EXPECT_EQ(FileChecksum(dir / "a"), FileChecksum(dir / "a"));
}

TEST(Manifest, ErrorsNameTheFile) {
  TempDir dir;
  testing::ExpectErrorContaining<DataError>([&] { ReadManifest(dir.path()); }, "headway extract");
  testing::WriteText(dir / "manifest.yaml",
                     "headway_manifest: 1\nsequence: /x\ncamera: {fx: 1, "
                     "fy: 1, cx: 1, cy: 1}\nextra: 2\n");
  EXPECT_THROW(ReadManifest(dir.path()), DataError);
  testing::WriteText(dir / "manifest.yaml", "headway_manifest: 7\nsequence: /x\n");
  EXPECT_THROW(ReadManifest(dir.path()), DataError);
}

}  // namespace
}  // namespace headway::io
