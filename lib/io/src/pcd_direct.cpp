#include "pcd_direct.hpp"

#include <fmt/format.h>

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <stdexcept>
#include <vector>

#include "headway/core/large_page_allocator.hpp"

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

namespace {

// A PCD header as written (v0.7, and v0.5/0.6 files that say COLUMNS): the words after each key,
// up to and including the DATA line. Keys other than these are kept out (PCL skips them too).
struct PcdHeader {
  std::vector<std::string_view> version, fields, size, type, count, data;
  std::optional<std::uint64_t> width, height, points;
  std::optional<std::array<float, 7>> viewpoint;
  std::size_t data_offset = 0;  // the first byte after the DATA line
};

// nullopt when there is no DATA line, a known key repeats, or WIDTH / HEIGHT / POINTS /
// VIEWPOINT do not hold their numbers.
std::optional<PcdHeader> ParseHeader(std::string_view bytes) {
  PcdHeader h;
  std::size_t pos = 0;
  // At most 64 KB of header: a PCD header is a dozen short lines.
  while (pos < bytes.size() && pos < (std::size_t{1} << 16)) {
    const std::size_t end = bytes.find('\n', pos);
    if (end == std::string_view::npos) return std::nullopt;
    const std::string_view line = bytes.substr(pos, end - pos);
    pos = end + 1;
    if (line.empty() || line[0] == '#') continue;
    auto w = Words(line);
    if (w.empty()) continue;
    const std::string_view key = w[0];
    w.erase(w.begin());
    auto list = [&](std::vector<std::string_view>& into) {
      if (!into.empty()) return false;
      into = w;
      return !into.empty();
    };
    auto number = [&](std::optional<std::uint64_t>& into) {
      std::uint64_t v = 0;
      if (into || w.size() != 1 || !Parse(w[0], v)) return false;
      into = v;
      return true;
    };
    bool ok = true;
    if (key == "VERSION") {
      ok = list(h.version);
    } else if (key == "FIELDS" || key == "COLUMNS") {
      ok = list(h.fields);
    } else if (key == "SIZE") {
      ok = list(h.size);
    } else if (key == "TYPE") {
      ok = list(h.type);
    } else if (key == "COUNT") {
      ok = list(h.count);
    } else if (key == "WIDTH") {
      ok = number(h.width);
    } else if (key == "HEIGHT") {
      ok = number(h.height);
    } else if (key == "POINTS") {
      ok = number(h.points);
    } else if (key == "VIEWPOINT") {
      std::array<float, 7> v{};
      ok = !h.viewpoint && w.size() == 7;
      for (std::size_t i = 0; ok && i < 7; ++i) ok = Parse(w[i], v[i]);
      if (ok) h.viewpoint = v;
    } else if (key == "DATA") {
      if (!list(h.data)) return std::nullopt;
      h.data_offset = pos;
      return h;
    }
    if (!ok) return std::nullopt;
  }
  return std::nullopt;
}

bool Is(const std::vector<std::string_view>& words, std::initializer_list<const char*> want) {
  if (words.size() != want.size()) return false;
  std::size_t i = 0;
  for (const char* w : want) {
    if (words[i++] != w) return false;
  }
  return true;
}

}  // namespace

bool PlausiblePcd(std::string_view bytes) {
  const auto h = ParseHeader(bytes);
  if (!h || h->fields.empty() || h->size.size() != h->fields.size() ||
      h->type.size() != h->fields.size() ||
      !(h->count.empty() || h->count.size() == h->fields.size()) || !h->width || !h->points ||
      h->data.size() != 1) {
    return false;
  }
  const std::uint64_t height = h->height.value_or(1);
  if (*h->width > (std::uint64_t{1} << 32) || height > (std::uint64_t{1} << 32) ||
      *h->width * height != *h->points) {
    return false;
  }
  std::uint64_t point_bytes = 0;
  for (std::size_t i = 0; i < h->fields.size(); ++i) {
    std::uint64_t size = 0, count = 1;
    if (!Parse(h->size[i], size) || !(size == 1 || size == 2 || size == 4 || size == 8)) {
      return false;
    }
    if (!(h->type[i] == "I" || h->type[i] == "U" || h->type[i] == "F")) return false;
    if (!h->count.empty() && (!Parse(h->count[i], count) || count == 0 || count > 1u << 20)) {
      return false;
    }
    point_bytes += size * count;
  }
  const std::uint64_t left = bytes.size() - h->data_offset;
  const std::string_view data = h->data[0];
  if (data == "ascii") return true;
  if (data == "binary") return *h->points <= left / point_bytes;
  if (data == "binary_compressed") return left >= 8;
  return false;
}

std::optional<pointcloud::ColorCloud> DecodeOwnPcd(std::string_view bytes) {
  const auto h = ParseHeader(bytes);
  if (!h || !(h->version.empty() || Is(h->version, {"0.7"})) ||
      !Is(h->fields, {"x", "y", "z", "rgb"}) || !Is(h->size, {"4", "4", "4", "4"}) ||
      !Is(h->type, {"F", "F", "F", "U"}) || !Is(h->count, {"1", "1", "1", "1"}) ||
      !Is(h->data, {"binary_compressed"}) || !h->width || !h->height || !h->points ||
      !h->viewpoint) {
    return std::nullopt;
  }
  const std::uint64_t points = *h->points;
  if (*h->width > 0xffffffffu || *h->height > 0xffffffffu || *h->width * *h->height != points ||
      points == 0 || points > kMaxPoints) {
    return std::nullopt;
  }
  pointcloud::ColorCloud cloud;
  const auto& v = *h->viewpoint;
  cloud.sensor_origin_ = Eigen::Vector4f(v[0], v[1], v[2], 0.0f);
  cloud.sensor_orientation_ = Eigen::Quaternionf(v[3], v[4], v[5], v[6]);
  const auto width = static_cast<std::uint32_t>(*h->width);
  const auto height = static_cast<std::uint32_t>(*h->height);
  std::size_t pos = h->data_offset;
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
  cloud.points.reserve(n);  // a roadway's: 300 MB, faulted in as huge pages where it can be
  core::AdviseHugePages(cloud.points.data(), n * sizeof(pcl::PointXYZRGB));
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
