#include "headway/io/sequence.hpp"

#include <fmt/printf.h>

#include <algorithm>
#include <cstdio>

#include "camera_yaml.hpp"
#include "headway/core/association.hpp"
#include "headway/io/atomic_file.hpp"
#include "headway/io/error.hpp"
#include "headway/io/trajectory_io.hpp"
#include "text_reader.hpp"
#include "yaml_util.hpp"

namespace headway::io {
namespace fs = std::filesystem;

std::vector<StampedFile> ReadImageList(const fs::path& file) {
  std::vector<StampedFile> list;
  const fs::path folder = fs::absolute(file).parent_path();
  for (const auto& line : internal::ReadTokenizedLines(file)) {
    internal::LineParser p(file, line);
    p.ExpectCount(2, "timestamp path");
    StampedFile entry{p.Double(0), folder / p.Token(1)};
    std::error_code ec;
    if (!fs::is_regular_file(entry.path, ec)) p.Fail("image " + p.Token(1) + " does not exist");
    list.push_back(std::move(entry));
  }
  std::stable_sort(list.begin(), list.end(),
                   [](const StampedFile& a, const StampedFile& b) { return a.stamp < b.stamp; });
  return list;
}

namespace {

std::vector<RgbdFrame> ReadAssociations(const fs::path& file) {
  std::vector<RgbdFrame> frames;
  const fs::path folder = fs::absolute(file).parent_path();
  for (const auto& line : internal::ReadTokenizedLines(file)) {
    internal::LineParser p(file, line);
    p.ExpectCount(4, "t_rgb rgb_path t_depth depth_path");
    RgbdFrame f{p.Double(0), folder / p.Token(1), p.Double(2), folder / p.Token(3)};
    std::error_code ec;
    if (!fs::is_regular_file(f.rgb, ec)) p.Fail("image " + p.Token(1) + " does not exist");
    if (!fs::is_regular_file(f.depth, ec)) p.Fail("image " + p.Token(3) + " does not exist");
    frames.push_back(std::move(f));
  }
  std::stable_sort(frames.begin(), frames.end(), [](const RgbdFrame& x, const RgbdFrame& y) {
    return x.rgb_stamp < y.rgb_stamp;
  });
  return frames;
}

std::vector<double> Stamps(const std::vector<StampedFile>& files) {
  std::vector<double> stamps;
  for (const auto& f : files) stamps.push_back(f.stamp);
  return stamps;
}

}  // namespace

Sequence ReadSequence(const fs::path& folder_in, const SequenceOptions& options) {
  const fs::path folder = fs::absolute(folder_in).lexically_normal();
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) throw DataError(folder, "", "sequence folder does not exist");
  Sequence seq;
  seq.root = folder;

  if (fs::exists(folder / "associations.txt")) {
    seq.frames = ReadAssociations(folder / "associations.txt");
  } else {
    if (!fs::exists(folder / "rgb.txt")) throw DataError(folder / "rgb.txt", "", "missing");
    if (!fs::exists(folder / "depth.txt")) throw DataError(folder / "depth.txt", "", "missing");
    const auto rgb = ReadImageList(folder / "rgb.txt");
    const auto depth = ReadImageList(folder / "depth.txt");
    for (const auto& [i, j] : core::AssociateStamps(Stamps(rgb), Stamps(depth), 0.0,
                                                    options.max_association_difference)) {
      seq.frames.push_back({rgb[i].stamp, rgb[i].path, depth[j].stamp, depth[j].path});
    }
    if (!rgb.empty() && !depth.empty() && seq.frames.empty()) {
      throw DataError(folder / "depth.txt", "",
                      "no depth image within " +
                          std::to_string(options.max_association_difference) +
                          " s of any colour image in rgb.txt");
    }
  }
  if (seq.frames.empty()) throw DataError(folder, "", "the sequence has no frames");

  if (fs::exists(folder / "camera.yaml")) {
    seq.camera = ReadCameraYaml(folder / "camera.yaml");
    seq.camera_source = "camera.yaml";
  } else if (auto preset = core::TumPresetFromName(folder.string())) {
    seq.camera.intrinsics = *preset;
    seq.camera_source = "TUM preset from the folder name";
    seq.depth_registered = true;
  } else {
    throw DataError(folder, "",
                    "no camera.yaml and the folder name names no TUM camera (freiburg1/2/3)");
  }
  if (fs::exists(folder / "groundtruth.txt")) {
    seq.groundtruth = ReadTumTrajectory(folder / "groundtruth.txt");
  }
  if (fs::exists(folder / "laser.txt")) seq.laser = folder / "laser.txt";
  return seq;
}

void WriteImageList(const fs::path& file,
                    const std::vector<std::pair<double, std::string>>& entries) {
  WriteAtomically(file, [&](std::ostream& out) {
    out << "# timestamp filename\n";
    std::string buf;
    for (const auto& [stamp, path] : entries) {
      buf = fmt::sprintf("%.6f ", stamp);
      out << buf << path << "\n";
    }
  });
}

CameraConfig ReadCameraYaml(const fs::path& file) {
  const YAML::Node root = internal::LoadYamlFile(file);
  internal::YamlMap map(file, root, "");
  CameraConfig camera = internal::CameraFromYaml(map);
  map.RejectUnknownKeys();
  return camera;
}

void WriteCameraYaml(const fs::path& file, const CameraConfig& camera) {
  YAML::Emitter out;
  out.SetDoublePrecision(12);
  internal::EmitCamera(out, camera);
  const std::string text = std::string(out.c_str()) + "\n";
  WriteAtomically(file, [&](std::ostream& o) { o << text; });
}

}  // namespace headway::io
