#include "headway/io/survey_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "headway/io/atomic_file.hpp"

namespace headway::io {
namespace {

// Little-endian field writers into a byte buffer.
class Bytes {
 public:
  template <typename T>
  void Put(T v) {
    static_assert(std::is_arithmetic_v<T>);
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));  // the build targets little-endian machines (x86-64, arm64)
    data_.insert(data_.end(), b, b + sizeof(T));
  }
  // A fixed-size char field, zero padded.
  void Text(const std::string& s, std::size_t size) {
    for (std::size_t i = 0; i < size; ++i) data_.push_back(i < s.size() ? s[i] : '\0');
  }
  std::size_t size() const { return data_.size(); }
  std::vector<unsigned char>& data() { return data_; }

 private:
  std::vector<unsigned char> data_;
};

static_assert(std::numeric_limits<double>::is_iec559, "LAS and PLY need IEEE-754 doubles");

constexpr std::uint16_t kHeaderSize = 375;  // LAS 1.4
constexpr std::uint16_t kVlrHeaderSize = 54;
constexpr std::uint16_t kFormat7Length = 36;

}  // namespace

void WriteLas(const std::filesystem::path& file, const std::vector<SurveyPoint>& points,
              const LasInfo& info) {
  if (!(info.scale > 0.0)) throw std::invalid_argument("LAS scale must be > 0");
  if (info.software.size() > 31) throw std::invalid_argument("LAS software name over 31 chars");
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(0.0), hi = lo;
  if (!points.empty()) {
    lo = hi = points.front().xyz;
    for (const auto& p : points) {
      lo = lo.cwiseMin(p.xyz);
      hi = hi.cwiseMax(p.xyz);
    }
  }
  const Eigen::Vector3d offset = (0.5 * (lo + hi)).array().round();
  auto quantise = [&](double v, int axis) {
    const double q = std::round((v - offset[axis]) / info.scale);
    if (std::abs(q) > 2147483647.0) {
      throw std::invalid_argument("LAS: a coordinate does not fit 32 bits at this scale");
    }
    return static_cast<std::int32_t>(q);
  };
  // Bounds of the stored (quantised) coordinates, as readers recompute them.
  Eigen::Vector3d qlo = Eigen::Vector3d::Zero(), qhi = qlo;
  for (std::size_t i = 0; i < points.size(); ++i) {
    Eigen::Vector3d q;
    for (int a = 0; a < 3; ++a) q[a] = quantise(points[i].xyz[a], a) * info.scale + offset[a];
    if (i == 0) qlo = qhi = q;
    qlo = qlo.cwiseMin(q);
    qhi = qhi.cwiseMax(q);
  }
  const std::string wkt = info.wkt + std::string(1, '\0');  // null-terminated, as the spec asks
  if (wkt.size() > 65535) throw std::invalid_argument("LAS: WKT longer than a VLR holds");

  Bytes h;
  h.Text("LASF", 4);
  h.Put<std::uint16_t>(0);       // file source id
  h.Put<std::uint16_t>(1 << 4);  // global encoding: WKT (bit 4); GPS week time (bit 0 clear)
  h.Text("", 16);                // project GUID
  h.Put<std::uint8_t>(1);        // version 1.4
  h.Put<std::uint8_t>(4);
  h.Text("OTHER", 32);  // system identifier: not an airborne system
  h.Text(info.software, 32);
  h.Put<std::uint16_t>(0);  // creation day of year: unknown
  h.Put<std::uint16_t>(0);  // creation year: unknown
  h.Put<std::uint16_t>(kHeaderSize);
  h.Put<std::uint32_t>(kHeaderSize + kVlrHeaderSize + static_cast<std::uint32_t>(wkt.size()));
  h.Put<std::uint32_t>(1);  // VLRs
  h.Put<std::uint8_t>(7);   // point data record format
  h.Put<std::uint16_t>(kFormat7Length);
  h.Put<std::uint32_t>(0);  // legacy point count: 0 for formats 6-10
  for (int i = 0; i < 5; ++i) h.Put<std::uint32_t>(0);
  for (int a = 0; a < 3; ++a) h.Put<double>(info.scale);
  for (int a = 0; a < 3; ++a) h.Put<double>(offset[a]);
  for (int a = 0; a < 3; ++a) {
    h.Put<double>(qhi[a]);
    h.Put<double>(qlo[a]);
  }
  h.Put<std::uint64_t>(0);  // start of waveform data
  h.Put<std::uint64_t>(0);  // start of the first EVLR
  h.Put<std::uint32_t>(0);  // EVLRs
  h.Put<std::uint64_t>(points.size());
  h.Put<std::uint64_t>(points.size());  // every point is return 1 of 1
  for (int i = 1; i < 15; ++i) h.Put<std::uint64_t>(0);
  if (h.size() != kHeaderSize) throw std::logic_error("LAS header size");
  // The WKT VLR.
  h.Put<std::uint16_t>(0);  // reserved
  h.Text("LASF_Projection", 16);
  h.Put<std::uint16_t>(2112);
  h.Put<std::uint16_t>(static_cast<std::uint16_t>(wkt.size()));
  h.Text("OGC coordinate system WKT", 32);
  for (char c : wkt) h.Put<char>(c);
  for (const SurveyPoint& p : points) {
    for (int a = 0; a < 3; ++a) h.Put<std::int32_t>(quantise(p.xyz[a], a));
    h.Put<std::uint16_t>(p.intensity);
    h.Put<std::uint8_t>(0x11);  // return 1 of 1
    h.Put<std::uint8_t>(0);     // classification flags, channel, scan direction, edge
    h.Put<std::uint8_t>(1);     // classification: unclassified
    h.Put<std::uint8_t>(0);     // user data
    h.Put<std::int16_t>(0);     // scan angle
    h.Put<std::uint16_t>(0);    // point source id
    h.Put<double>(p.time);
    h.Put<std::uint16_t>(static_cast<std::uint16_t>(p.r * 257));  // 8 -> 16 bits
    h.Put<std::uint16_t>(static_cast<std::uint16_t>(p.g * 257));
    h.Put<std::uint16_t>(static_cast<std::uint16_t>(p.b * 257));
  }
  WriteBytesAtomically(file, h.data());
}

void WritePly(const std::filesystem::path& file, const std::vector<SurveyPoint>& points,
              const std::vector<float>* scalar, const std::string& scalar_name) {
  if (scalar && scalar->size() != points.size()) {
    throw std::invalid_argument("PLY: one scalar per point");
  }
  std::string header = "ply\nformat binary_little_endian 1.0\ncomment written by headway\n";
  header += "element vertex " + std::to_string(points.size()) + "\n";
  header += "property double x\nproperty double y\nproperty double z\n";
  header += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (scalar) header += "property float " + scalar_name + "\n";
  header += "end_header\n";
  Bytes b;
  b.Text(header, header.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const SurveyPoint& p = points[i];
    for (int a = 0; a < 3; ++a) b.Put<double>(p.xyz[a]);
    b.Put<std::uint8_t>(p.r);
    b.Put<std::uint8_t>(p.g);
    b.Put<std::uint8_t>(p.b);
    if (scalar) b.Put<float>((*scalar)[i]);
  }
  WriteBytesAtomically(file, b.data());
}

}  // namespace headway::io
