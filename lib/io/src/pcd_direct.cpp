#include "pcd_direct.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <vector>

extern "C" {
#include <liblzf/lzf.h>
}

namespace headway::io::internal {
namespace {

constexpr std::size_t kFieldBytes = 4;  // x, y, z (float) and rgb (uint32), one each
constexpr std::size_t kFields = 4;
constexpr std::size_t kMaxPoints = std::size_t{1} << 28;  // 16 bytes a point under 2^32

void PutU32(std::string& s, std::uint32_t v) {
  for (int b = 0; b < 4; ++b) s.push_back(static_cast<char>((v >> (8 * b)) & 0xffu));
}

std::uint32_t GetU32(const char* p) {
  std::uint32_t v = 0;
  for (int b = 3; b >= 0; --b) v = v << 8 | static_cast<unsigned char>(p[b]);
  return v;
}

// The words of one header line after its key.
std::vector<std::string_view> Words(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

template <typename T>
bool Parse(std::string_view word, T& value) {
  const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), value);
  return ec == std::errc() && end == word.data() + word.size();
}

bool WordsAre(const std::vector<std::string_view>& words, std::initializer_list<const char*> want) {
  if (words.size() != want.size() + 1) return false;
  std::size_t i = 1;
  for (const char* w : want) {
    if (words[i++] != w) return false;
  }
  return true;
}

}  // namespace

std::string EncodePcdBinaryCompressed(const pointcloud::ColorCloud& cloud) {
  const std::size_t n = cloud.size();
  if (n > kMaxPoints) throw std::length_error("PCD: a cloud of more than 2^28 points");
  std::uint32_t width = cloud.width, height = cloud.height;
  if (static_cast<std::size_t>(width) * height != n)
    width = static_cast<std::uint32_t>(n), height = 1;
  const auto& o = cloud.sensor_origin_;
  const auto& q = cloud.sensor_orientation_;
  std::string file = fmt::format(
      "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z rgb\n"
      "SIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH {}\nHEIGHT {}\n"
      "VIEWPOINT {:g} {:g} {:g} {:g} {:g} {:g} {:g}\nPOINTS {}\nDATA binary_compressed\n",
      width, height, o[0], o[1], o[2], q.w(), q.x(), q.y(), q.z(), n);
  // Field by field: every x, then every y, z, rgb.
  std::vector<char> fields(n * kFields * kFieldBytes);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = cloud.points[i];
    std::memcpy(&fields[(0 * n + i) * kFieldBytes], &p.x, kFieldBytes);
    std::memcpy(&fields[(1 * n + i) * kFieldBytes], &p.y, kFieldBytes);
    std::memcpy(&fields[(2 * n + i) * kFieldBytes], &p.z, kFieldBytes);
    std::memcpy(&fields[(3 * n + i) * kFieldBytes], &p.rgba, kFieldBytes);
  }
  // LZF grows incompressible data by at most one byte in 32 (a literal run's length byte).
  std::vector<char> packed(fields.size() + fields.size() / 16 + 64);
  const unsigned int size =
      fields.empty() ? 0
                     : lzf_compress(fields.data(), static_cast<unsigned int>(fields.size()),
                                    packed.data(), static_cast<unsigned int>(packed.size()));
  if (size == 0 && !fields.empty()) throw std::runtime_error("PCD: LZF compression failed");
  PutU32(file, size);
  PutU32(file, static_cast<std::uint32_t>(fields.size()));
  file.append(packed.data(), size);
  return file;
}

std::optional<pointcloud::ColorCloud> DecodeOwnPcd(std::string_view bytes) {
  pointcloud::ColorCloud cloud;
  std::size_t pos = 0;
  std::uint32_t width = 0, height = 0;
  std::uint64_t points = 0;
  bool have_fields = false, have_size = false, have_type = false, have_count = false;
  bool have_width = false, have_height = false, have_points = false;
  while (true) {
    const std::size_t end = bytes.find('\n', pos);
    if (end == std::string_view::npos) return std::nullopt;
    const std::string_view line = bytes.substr(pos, end - pos);
    pos = end + 1;
    if (line.empty() || line[0] == '#') continue;
    const auto w = Words(line);
    if (w.empty()) continue;
    const std::string_view key = w[0];
    if (key == "VERSION") {
      if (!WordsAre(w, {"0.7"})) return std::nullopt;
    } else if (key == "FIELDS") {
      if (!(have_fields = WordsAre(w, {"x", "y", "z", "rgb"}))) return std::nullopt;
    } else if (key == "SIZE") {
      if (!(have_size = WordsAre(w, {"4", "4", "4", "4"}))) return std::nullopt;
    } else if (key == "TYPE") {
      if (!(have_type = WordsAre(w, {"F", "F", "F", "U"}))) return std::nullopt;
    } else if (key == "COUNT") {
      if (!(have_count = WordsAre(w, {"1", "1", "1", "1"}))) return std::nullopt;
    } else if (key == "WIDTH") {
      if (w.size() != 2 || !Parse(w[1], width)) return std::nullopt;
      have_width = true;
    } else if (key == "HEIGHT") {
      if (w.size() != 2 || !Parse(w[1], height)) return std::nullopt;
      have_height = true;
    } else if (key == "POINTS") {
      if (w.size() != 2 || !Parse(w[1], points)) return std::nullopt;
      have_points = true;
    } else if (key == "VIEWPOINT") {
      float v[7];
      if (w.size() != 8) return std::nullopt;
      for (int i = 0; i < 7; ++i) {
        if (!Parse(w[static_cast<std::size_t>(i) + 1], v[i])) return std::nullopt;
      }
      cloud.sensor_origin_ = Eigen::Vector4f(v[0], v[1], v[2], 0.0f);
      cloud.sensor_orientation_ = Eigen::Quaternionf(v[3], v[4], v[5], v[6]);
    } else if (key == "DATA") {
      if (!WordsAre(w, {"binary_compressed"})) return std::nullopt;
      break;
    } else {
      return std::nullopt;
    }
  }
  if (!(have_fields && have_size && have_type && have_count && have_width && have_height &&
        have_points) ||
      static_cast<std::uint64_t>(width) * height != points || points == 0 || points > kMaxPoints) {
    return std::nullopt;
  }
  const std::size_t n = static_cast<std::size_t>(points);
  if (bytes.size() - pos < 8) return std::nullopt;
  const std::uint32_t packed = GetU32(bytes.data() + pos);
  const std::uint32_t unpacked = GetU32(bytes.data() + pos + 4);
  pos += 8;
  if (unpacked != n * kFields * kFieldBytes || bytes.size() - pos != packed) return std::nullopt;
  std::vector<char> fields(unpacked);
  if (lzf_decompress(bytes.data() + pos, packed, fields.data(), unpacked) != unpacked) {
    return std::nullopt;
  }
  cloud.resize(n);
  cloud.width = width;
  cloud.height = height;
  bool dense = true;
  for (std::size_t i = 0; i < n; ++i) {
    auto& p = cloud.points[i];
    std::memcpy(&p.x, &fields[(0 * n + i) * kFieldBytes], kFieldBytes);
    std::memcpy(&p.y, &fields[(1 * n + i) * kFieldBytes], kFieldBytes);
    std::memcpy(&p.z, &fields[(2 * n + i) * kFieldBytes], kFieldBytes);
    std::memcpy(&p.rgba, &fields[(3 * n + i) * kFieldBytes], kFieldBytes);
    dense = dense && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
  }
  cloud.is_dense = dense;
  return cloud;
}

}  // namespace headway::io::internal
