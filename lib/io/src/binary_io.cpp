#include <cstring>
#include <fstream>
#include <iterator>
#include <string>

#include "headway/io/atomic_file.hpp"
#include "headway/io/error.hpp"
#include "headway/io/feature_io.hpp"

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "the binary formats are little-endian; this build assumes a little-endian host");

namespace headway::io {
namespace {

constexpr char kFeatureMagic[8] = {'H', 'W', 'F', 'E', 'A', 'T', '\0', '\1'};
constexpr char kMatchMagic[8] = {'H', 'W', 'M', 'T', 'C', 'H', '\0', '\1'};
constexpr std::size_t kHeaderBytes = 8 + 4 + 8;
// u, v, octave, angle, response, descriptor, x, y, z
constexpr std::size_t kKeypointBytes = 4 + 4 + 4 + 4 + 4 + 32 + 12;
constexpr std::size_t kFrameHeaderBytes = 4 + 8 + 4;
constexpr std::size_t kMatchBytes = 12;
constexpr std::size_t kPairHeaderBytes = 12;

class ByteWriter {
 public:
  template <typename T>
  void Put(const T& value) {
    const auto* p = reinterpret_cast<const unsigned char*>(&value);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  void PutRaw(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    bytes_.insert(bytes_.end(), p, p + n);
  }
  const std::vector<unsigned char>& bytes() const { return bytes_; }

 private:
  std::vector<unsigned char> bytes_;
};

class ByteReader {
 public:
  ByteReader(std::filesystem::path file, std::vector<unsigned char> bytes)
      : file_(std::move(file)), bytes_(std::move(bytes)) {}

  template <typename T>
  T Get() {
    T value;
    GetRaw(&value, sizeof(T));
    return value;
  }
  void GetRaw(void* out, std::size_t n) {
    if (remaining() < n) Fail("truncated file");
    std::memcpy(out, bytes_.data() + pos_, n);
    pos_ += n;
  }
  std::size_t remaining() const { return bytes_.size() - pos_; }
  void set_record(std::uint64_t record) { record_ = record; }
  [[noreturn]] void Fail(const std::string& what) const {
    const std::string where =
        record_ == kNoRecord ? "byte " + std::to_string(pos_) : "record " + std::to_string(record_);
    throw DataError(file_, where, what);
  }

  static constexpr std::uint64_t kNoRecord = ~0ULL;

 private:
  std::filesystem::path file_;
  std::vector<unsigned char> bytes_;
  std::size_t pos_ = 0;
  std::uint64_t record_ = kNoRecord;
};

std::vector<unsigned char> Slurp(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw DataError(file, "", "cannot open");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::uint64_t ReadHeader(ByteReader& r, const char (&magic)[8], std::uint32_t version,
                         const char* kind) {
  char got[8];
  if (r.remaining() < kHeaderBytes) r.Fail(std::string("too short for a ") + kind + " file");
  r.GetRaw(got, 8);
  if (std::memcmp(got, magic, 8) != 0) r.Fail(std::string("not a ") + kind + " file (bad magic)");
  const auto v = r.Get<std::uint32_t>();
  if (v != version) {
    r.Fail("format version " + std::to_string(v) + ", this build reads " + std::to_string(version));
  }
  return r.Get<std::uint64_t>();
}

}  // namespace

std::vector<core::FrameFeatures> ReadFeatures(const std::filesystem::path& file) {
  ByteReader r(file, Slurp(file));
  const std::uint64_t count = ReadHeader(r, kFeatureMagic, kFeatureFormatVersion, "features");
  if (count > r.remaining() / kFrameHeaderBytes) r.Fail("record count exceeds the file size");
  std::vector<core::FrameFeatures> frames(count);
  for (std::uint64_t i = 0; i < count; ++i) {
    r.set_record(i);
    auto& f = frames[i];
    f.frame = r.Get<std::uint32_t>();
    f.stamp = r.Get<double>();
    const auto n = r.Get<std::uint32_t>();
    if (n > r.remaining() / kKeypointBytes) r.Fail("keypoint count exceeds the file size");
    f.keypoints.resize(n);
    for (auto& k : f.keypoints) {
      k.u = r.Get<float>();
      k.v = r.Get<float>();
      k.octave = r.Get<std::int32_t>();
      k.angle = r.Get<float>();
      k.response = r.Get<float>();
      r.GetRaw(k.descriptor.data(), k.descriptor.size());
      k.point.x() = r.Get<float>();
      k.point.y() = r.Get<float>();
      k.point.z() = r.Get<float>();
    }
  }
  r.set_record(ByteReader::kNoRecord);
  if (r.remaining() != 0) r.Fail("trailing bytes after the last record");
  return frames;
}

void WriteFeatures(const std::filesystem::path& file,
                   const std::vector<core::FrameFeatures>& frames) {
  ByteWriter w;
  w.PutRaw(kFeatureMagic, 8);
  w.Put(kFeatureFormatVersion);
  w.Put(static_cast<std::uint64_t>(frames.size()));
  for (const auto& f : frames) {
    w.Put(f.frame);
    w.Put(f.stamp);
    w.Put(static_cast<std::uint32_t>(f.keypoints.size()));
    for (const auto& k : f.keypoints) {
      w.Put(k.u);
      w.Put(k.v);
      w.Put(k.octave);
      w.Put(k.angle);
      w.Put(k.response);
      w.PutRaw(k.descriptor.data(), k.descriptor.size());
      w.Put(k.point.x());
      w.Put(k.point.y());
      w.Put(k.point.z());
    }
  }
  WriteBytesAtomically(file, w.bytes());
}

std::vector<core::FrameMatches> ReadMatches(const std::filesystem::path& file) {
  ByteReader r(file, Slurp(file));
  const std::uint64_t count = ReadHeader(r, kMatchMagic, kMatchFormatVersion, "matches");
  if (count > r.remaining() / kPairHeaderBytes) r.Fail("record count exceeds the file size");
  std::vector<core::FrameMatches> pairs(count);
  for (std::uint64_t i = 0; i < count; ++i) {
    r.set_record(i);
    auto& p = pairs[i];
    p.frame_a = r.Get<std::uint32_t>();
    p.frame_b = r.Get<std::uint32_t>();
    const auto n = r.Get<std::uint32_t>();
    if (n > r.remaining() / kMatchBytes) r.Fail("match count exceeds the file size");
    p.matches.resize(n);
    for (auto& m : p.matches) {
      m.query = r.Get<std::uint32_t>();
      m.train = r.Get<std::uint32_t>();
      m.distance = r.Get<std::uint32_t>();
    }
  }
  r.set_record(ByteReader::kNoRecord);
  if (r.remaining() != 0) r.Fail("trailing bytes after the last record");
  return pairs;
}

void WriteMatches(const std::filesystem::path& file, const std::vector<core::FrameMatches>& pairs) {
  ByteWriter w;
  w.PutRaw(kMatchMagic, 8);
  w.Put(kMatchFormatVersion);
  w.Put(static_cast<std::uint64_t>(pairs.size()));
  for (const auto& p : pairs) {
    w.Put(p.frame_a);
    w.Put(p.frame_b);
    w.Put(static_cast<std::uint32_t>(p.matches.size()));
    for (const auto& m : p.matches) {
      w.Put(m.query);
      w.Put(m.train);
      w.Put(m.distance);
    }
  }
  WriteBytesAtomically(file, w.bytes());
}

}  // namespace headway::io
