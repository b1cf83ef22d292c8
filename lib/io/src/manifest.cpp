#include "headway/io/manifest.hpp"

#include <fmt/printf.h>
#include <zlib.h>

#include <cstdint>
#include <ctime>
#include <fstream>
#include <mutex>
#include <optional>
#include <utility>

#include "camera_yaml.hpp"
#include "headway/io/atomic_file.hpp"
#include "headway/io/error.hpp"
#include "headway/io/file_state.hpp"
#include "yaml_util.hpp"

namespace headway::io {
namespace fs = std::filesystem;
namespace {

std::map<std::string, std::string> StringMap(const internal::YamlMap& parent,
                                             const std::string& key) {
  std::map<std::string, std::string> out;
  if (!parent.Has(key)) return out;
  const YAML::Node n = parent.Get(key);
  if (!n.IsMap()) parent.Fail(n, "'" + key + "' must be a map");
  for (const auto& item : n) {
    if (!item.second.IsScalar()) parent.Fail(item.second, "'" + key + "' values must be scalars");
    out[item.first.Scalar()] = item.second.Scalar();
  }
  return out;
}

// Checksums this process computed, by file state: `headway run`'s stages record and check the
// same inputs (features.hwf, 38 MB for 600 frames, 46 ms a pass) four times.
std::mutex checksum_mutex;
std::map<std::pair<std::string, FileState>, std::string> checksums;

}  // namespace

std::string FileChecksum(const fs::path& file) {
  const std::optional<FileState> state = StateOf(file);
  if (state) {
    std::lock_guard<std::mutex> lock(checksum_mutex);
    const auto it = checksums.find({file.string(), *state});
    if (it != checksums.end()) return it->second;
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw DataError(file, "", "cannot open");
  uLong crc = crc32(0L, Z_NULL, 0);
  std::uint64_t size = 0;
  char buffer[1 << 16];
  while (in) {
    in.read(buffer, sizeof(buffer));
    const auto n = in.gcount();
    if (n <= 0) break;
    crc = crc32(crc, reinterpret_cast<const Bytef*>(buffer), static_cast<uInt>(n));
    size += static_cast<std::uint64_t>(n);
  }
  std::string sum = fmt::sprintf("%08lx-%llu", crc, static_cast<unsigned long long>(size));
  // Kept only when the file did not change while it was read.
  if (state && StateOf(file) == state) {
    std::lock_guard<std::mutex> lock(checksum_mutex);
    checksums.emplace(std::make_pair(file.string(), *state), sum);
  }
  return sum;
}

std::string UtcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

fs::path ManifestPath(const fs::path& workspace) { return workspace / "manifest.yaml"; }

namespace {

// The last manifest text parsed or written, and what it holds: a run reads its manifest some
// three times a stage (0.7 ms a parse of a 12-stage manifest with yaml-cpp), between writes.
// Keyed by the whole text, so a hit is exactly what parsing would give.
struct LastManifest {
  std::mutex mutex;
  std::string text;
  std::optional<Manifest> manifest;
};
LastManifest& Last() {
  static LastManifest last;
  return last;
}

Manifest ParseManifest(const fs::path& file, const std::string& text);

}  // namespace

Manifest ReadManifest(const fs::path& workspace) {
  const fs::path file = ManifestPath(workspace);
  if (!fs::exists(file)) {
    throw DataError(file, "", "missing: run `headway extract SEQ --out WS` to make the workspace");
  }
  const std::string text = internal::ReadYamlText(file);
  LastManifest& last = Last();
  {
    std::lock_guard<std::mutex> lock(last.mutex);
    if (last.manifest && last.text == text) return *last.manifest;
  }
  Manifest m = ParseManifest(file, text);
  std::lock_guard<std::mutex> lock(last.mutex);
  last.text = text;
  last.manifest = m;
  return m;
}

namespace {

Manifest ParseManifest(const fs::path& file, const std::string& text) {
  const YAML::Node root = internal::LoadYamlText(file, text);
  internal::YamlMap map(file, root, "");
  const long long version = map.Int("headway_manifest");
  if (version != kManifestVersion) {
    map.Fail(map.Get("headway_manifest"), "manifest version " + std::to_string(version) +
                                              ", this build reads " +
                                              std::to_string(kManifestVersion));
  }
  Manifest m;
  m.sequence = map.String("sequence");
  {
    internal::YamlMap camera(file, map.Get("camera"), "camera");
    m.camera = internal::CameraFromYaml(camera);
    camera.RejectUnknownKeys();
  }
  if (map.Has("stages")) {
    const YAML::Node stages = map.Get("stages");
    internal::YamlMap stage_map(file, stages, "stages");
    for (const auto& item : stages) {
      const std::string name = item.first.Scalar();
      internal::YamlMap s(file, stage_map.Get(name), "stages." + name);
      StageRecord record;
      record.options = StringMap(s, "options");
      record.inputs = StringMap(s, "inputs");
      if (s.Has("outputs")) {
        const YAML::Node outputs = s.Get("outputs");
        if (!outputs.IsSequence()) s.Fail(outputs, "'outputs' must be a list");
        for (const auto& o : outputs) record.outputs.push_back(o.Scalar());
      }
      record.finished = s.String("finished", "");
      s.RejectUnknownKeys();
      m.stages[name] = std::move(record);
    }
  }
  map.RejectUnknownKeys();
  return m;
}

}  // namespace

void WriteManifest(const fs::path& workspace, const Manifest& m) {
  YAML::Emitter out;
  out.SetDoublePrecision(12);
  out << YAML::BeginMap;
  out << YAML::Key << "headway_manifest" << YAML::Value << kManifestVersion;
  out << YAML::Key << "sequence" << YAML::Value << m.sequence.string();
  out << YAML::Key << "camera" << YAML::Value;
  internal::EmitCamera(out, m.camera);
  out << YAML::Key << "stages" << YAML::Value << YAML::BeginMap;
  for (const auto& [name, record] : m.stages) {
    out << YAML::Key << name << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "options" << YAML::Value << YAML::BeginMap;
    for (const auto& [k, v] : record.options) out << YAML::Key << k << YAML::Value << v;
    out << YAML::EndMap;
    out << YAML::Key << "inputs" << YAML::Value << YAML::BeginMap;
    for (const auto& [k, v] : record.inputs) out << YAML::Key << k << YAML::Value << v;
    out << YAML::EndMap;
    out << YAML::Key << "outputs" << YAML::Value << YAML::BeginSeq;
    for (const auto& o : record.outputs) out << o;
    out << YAML::EndSeq;
    out << YAML::Key << "finished" << YAML::Value << record.finished;
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  out << YAML::EndMap;
  const std::string text = std::string(out.c_str()) + "\n";
  WriteAtomically(ManifestPath(workspace), [&](std::ostream& o) { o << text; });
}

Sequence ReadWorkspaceSequence(const Manifest& manifest) {
  Sequence seq = ReadSequence(manifest.sequence);
  seq.camera = manifest.camera;  // the camera the workspace was made with
  return seq;
}

void RecordStage(const fs::path& workspace, const std::string& stage,
                 const std::map<std::string, std::string>& options,
                 const std::vector<fs::path>& inputs, const std::vector<std::string>& outputs) {
  Manifest m = ReadManifest(workspace);
  StageRecord record;
  record.options = options;
  const fs::path ws = fs::absolute(workspace).lexically_normal();
  for (const auto& input : inputs) {
    const fs::path abs = fs::absolute(input).lexically_normal();
    const fs::path rel = abs.lexically_relative(ws);
    const bool inside = !rel.empty() && *rel.begin() != "..";
    record.inputs[(inside ? rel : abs).string()] = FileChecksum(abs);
  }
  record.outputs = outputs;
  record.finished = UtcNow();
  m.stages[stage] = record;
  WriteManifest(workspace, m);
}

void RequireCurrent(const fs::path& workspace, const Manifest& manifest, const std::string& stage,
                    const std::string& output) {
  const auto it = manifest.stages.find(stage);
  if (it == manifest.stages.end()) return;
  for (const auto& [name, checksum] : it->second.inputs) {
    const fs::path p = fs::path(name).is_absolute() ? fs::path(name) : workspace / name;
    if (fs::path(name).is_absolute() || !fs::exists(p)) continue;  // only the workspace's own
    if (FileChecksum(p) != checksum) {
      throw DataError(workspace / output, "",
                      "was made from an earlier " + name +
                          " (its checksum changed since): run `headway " + stage + "` again");
    }
  }
}

}  // namespace headway::io
