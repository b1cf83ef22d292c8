#include "yaml_util.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

namespace headway::io::internal {

namespace {

// YAML keys must be unique within a map, but yaml-cpp keeps every pair and reads the first: a
// repeated option would be silently ignored.
void RejectDuplicateKeys(const std::filesystem::path& file, const YAML::Node& node) {
  if (node.IsSequence()) {
    for (const auto& child : node) RejectDuplicateKeys(file, child);
  } else if (node.IsMap()) {
    std::set<std::string> seen;
    for (const auto& kv : node) {
      if (kv.first.IsScalar() && !seen.insert(kv.first.Scalar()).second) {
        throw DataError(file, static_cast<std::size_t>(kv.first.Mark().line + 1),
                        "duplicate key '" + kv.first.Scalar() + "'");
      }
      RejectDuplicateKeys(file, kv.second);
    }
  }
}

}  // namespace

std::string ReadYamlText(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw DataError(file, "", "cannot open");
  // Read in chunks, stopping at a NUL byte or past 64 MiB (no YAML input of Headway's is near
  // it), so that a device (/dev/zero) or an endless stream fails at once.
  constexpr std::size_t kMaxYaml = std::size_t{64} << 20;
  std::string text;
  char chunk[1 << 16];
  while (in.read(chunk, sizeof(chunk)) || in.gcount() > 0) {
    const auto n = static_cast<std::size_t>(in.gcount());
    if (std::memchr(chunk, '\0', n)) throw DataError(file, "", "binary data in a YAML file");
    text.append(chunk, n);
    if (text.size() > kMaxYaml) throw DataError(file, "", "more than 64 MiB: not a YAML input");
  }
  if (text.find('\0') != std::string::npos) throw DataError(file, "", "binary data in a YAML file");
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);  // a UTF-8 byte order mark
  return text;
}

YAML::Node LoadYamlText(const std::filesystem::path& file, const std::string& text) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw DataError(file, static_cast<std::size_t>(e.mark.line + 1), e.msg);
  }
  RejectDuplicateKeys(file, root);
  return root;
}

YAML::Node LoadYamlFile(const std::filesystem::path& file) {
  return LoadYamlText(file, ReadYamlText(file));
}

std::size_t LineOf(const YAML::Node& node) {
  const int line = node.Mark().line;
  return line >= 0 ? static_cast<std::size_t>(line + 1) : 0;
}

YamlMap::YamlMap(const std::filesystem::path& file, const YAML::Node& node, std::string context)
    : file_(file), node_(node), context_(std::move(context)) {
  if (!node_.IsMap()) {
    throw DataError(file_, LineOf(node_),
                    (context_.empty() ? "the file" : context_) + " must be a map of key: value");
  }
}

std::string YamlMap::Name(const std::string& key) const {
  return context_.empty() ? key : context_ + "." + key;
}

void YamlMap::Fail(const YAML::Node& at, const std::string& what) const {
  const std::size_t line = LineOf(at);
  if (line > 0) throw DataError(file_, line, what);
  throw DataError(file_, "", what);
}

bool YamlMap::Has(const std::string& key) const {
  used_.insert(key);
  return static_cast<bool>(node_[key]);
}

YAML::Node YamlMap::Read(const std::string& key) const {
  used_.insert(key);
  return node_[key];
}

YAML::Node YamlMap::Get(const std::string& key) const {
  YAML::Node n = Read(key);
  if (!n) Fail(node_, "missing key '" + Name(key) + "'");
  return n;
}

double YamlMap::Double(const std::string& key) const {
  const YAML::Node n = Get(key);
  double v = 0.0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v)) {
    Fail(n, "'" + Name(key) + "' must be a finite number");
  }
  return v;
}

double YamlMap::Double(const std::string& key, double fallback) const {
  return Has(key) ? Double(key) : fallback;
}

long long YamlMap::Int(const std::string& key) const {
  const YAML::Node n = Get(key);
  long long v = 0;
  if (!n.IsScalar() || !YAML::convert<long long>::decode(n, v)) {
    Fail(n, "'" + Name(key) + "' must be an integer");
  }
  return v;
}

long long YamlMap::Int(const std::string& key, long long fallback) const {
  return Has(key) ? Int(key) : fallback;
}

std::string YamlMap::String(const std::string& key) const {
  const YAML::Node n = Get(key);
  if (!n.IsScalar()) Fail(n, "'" + Name(key) + "' must be a string");
  return n.Scalar();
}

std::string YamlMap::String(const std::string& key, const std::string& fallback) const {
  return Has(key) ? String(key) : fallback;
}

std::vector<double> YamlMap::Doubles(const std::string& key) const {
  const YAML::Node n = Get(key);
  if (!n.IsSequence()) Fail(n, "'" + Name(key) + "' must be a list of numbers");
  std::vector<double> values;
  for (const auto& item : n) {
    double v = 0.0;
    if (!item.IsScalar() || !YAML::convert<double>::decode(item, v) || !std::isfinite(v)) {
      Fail(item, "'" + Name(key) + "' must hold finite numbers only");
    }
    values.push_back(v);
  }
  return values;
}

core::Pose3 YamlMap::Pose(const std::string& key) const {
  const std::vector<double> v = Doubles(key);
  if (v.size() != 7) Fail(Get(key), "'" + Name(key) + "' must be [tx, ty, tz, qx, qy, qz, qw]");
  const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
  if (q.norm() < 1e-9) Fail(Get(key), "'" + Name(key) + "' has a zero quaternion");
  return core::Pose3(q, Eigen::Vector3d(v[0], v[1], v[2]));
}

void YamlMap::RejectUnknownKeys() const {
  for (const auto& item : node_) {
    const std::string key = item.first.Scalar();
    if (!used_.count(key)) Fail(item.first, "unknown key '" + Name(key) + "'");
  }
}

void EmitPose(YAML::Emitter& out, const core::Pose3& pose) {
  const auto& t = pose.translation();
  const auto& q = pose.rotation();
  EmitDoubles(out, {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()});
}

void EmitDoubles(YAML::Emitter& out, const std::vector<double>& values) {
  out << YAML::Flow << YAML::BeginSeq;
  for (double v : values) out << v;
  out << YAML::EndSeq;
}

}  // namespace headway::io::internal
