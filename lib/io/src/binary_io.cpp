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
constexpr char kVocabularyMagic[8] = {'H', 'W', 'V', 'O', 'C', 'B', '\0', '\1'};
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

core::Vocabulary ReadVocabulary(const std::filesystem::path& file) {
  ByteReader r(file, Slurp(file));
  char got[8];
  if (r.remaining() < 8 + 4 + 4 + 4 + 8) r.Fail("too short for a vocabulary file");
  r.GetRaw(got, 8);
  if (std::memcmp(got, kVocabularyMagic, 8) != 0) r.Fail("not a vocabulary file (bad magic)");
  const auto version = r.Get<std::uint32_t>();
  if (version != kVocabularyFormatVersion) {
    r.Fail("format version " + std::to_string(version) + ", this build reads " +
           std::to_string(kVocabularyFormatVersion));
  }
  core::Vocabulary v;
  v.branching = static_cast<int>(r.Get<std::uint32_t>());
  v.levels = static_cast<int>(r.Get<std::uint32_t>());
  if (v.branching < 2 || v.branching > 64 || v.levels < 1 || v.levels > 8) {
    r.Fail("implausible branching or levels");
  }
  const auto n = r.Get<std::uint64_t>();
  if (n == 0 || n > r.remaining() / 40) r.Fail("node count exceeds the file size");
  v.nodes.resize(n);
  for (std::uint64_t i = 0; i < n; ++i) {
    r.set_record(i);
    auto& node = v.nodes[i];
    r.GetRaw(node.centroid.data(), 32);
    node.first_child = r.Get<std::int32_t>();
    node.word = r.Get<std::int32_t>();
    if (node.first_child >= 0 &&
        static_cast<std::uint64_t>(node.first_child) + static_cast<std::uint64_t>(v.branching) >
            n) {
      r.Fail("child index out of range");
    }
  }
  r.set_record(ByteReader::kNoRecord);
  const auto words = r.Get<std::uint64_t>();
  if (words > r.remaining() / 4) r.Fail("word count exceeds the file size");
  v.idf.resize(words);
  for (auto& w : v.idf) w = r.Get<float>();
  for (const auto& node : v.nodes) {
    if (node.first_child < 0 && (node.word < 0 || static_cast<std::uint64_t>(node.word) >= words)) {
      r.Fail("a leaf names a word the file does not have");
    }
  }
  if (r.remaining() != 0) r.Fail("trailing bytes after the last record");
  return v;
}

void WriteVocabulary(const std::filesystem::path& file, const core::Vocabulary& v) {
  ByteWriter w;
  w.PutRaw(kVocabularyMagic, 8);
  w.Put(kVocabularyFormatVersion);
  w.Put(static_cast<std::uint32_t>(v.branching));
  w.Put(static_cast<std::uint32_t>(v.levels));
  w.Put(static_cast<std::uint64_t>(v.nodes.size()));
  for (const auto& node : v.nodes) {
    w.PutRaw(node.centroid.data(), 32);
    w.Put(node.first_child);
    w.Put(node.word);
  }
  w.Put(static_cast<std::uint64_t>(v.idf.size()));
  for (float x : v.idf) w.Put(x);
  WriteBytesAtomically(file, w.bytes());
}

}  // namespace headway::io
