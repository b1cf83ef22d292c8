#include "headway/io/cloud_io.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

#include "headway/io/atomic_file.hpp"
#include "headway/io/error.hpp"
#include "pcd_direct.hpp"
#include "text_reader.hpp"

namespace headway::io {

void WritePointCloudPcd(const std::filesystem::path& file, const ColorCloud& cloud) {
  AtomicFile out(file);
  if (cloud.empty()) {
    // PCL refuses to write an empty cloud; an empty map is still a valid PCD.
    std::ofstream o(out.temp_path());
    o << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z rgb\n"
         "SIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH 0\nHEIGHT 1\n"
         "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 0\nDATA ascii\n";
    if (!o) throw std::runtime_error(file.string() + ": cannot write");
  } else {
    const std::string bytes = internal::EncodePcdBinaryCompressed(cloud);
    std::ofstream o(out.temp_path(), std::ios::binary);
    o.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    o.close();
    if (!o) throw std::runtime_error(file.string() + ": cannot write the point cloud");
  }
  out.Commit();
}

void WritePointCloudPly(const std::filesystem::path& file, const ColorCloud& cloud) {
  AtomicFile out(file);
  if (!pointcloud::SavePlyBinary(out.temp_path().string(), cloud)) {
    throw std::runtime_error(file.string() + ": cannot write the point cloud");
  }
  out.Commit();
}

ColorCloud ReadPointCloudPcd(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) throw DataError(file, "", "missing");
  {
    // The layout Headway writes is read here; any other PCD by PCL's reader.
    const std::string bytes = internal::ReadWholeFile(file);
    if (auto own = internal::DecodeOwnPcd(bytes)) return std::move(*own);
    if (!internal::PlausiblePcd(bytes)) {
      throw DataError(file, "", "not a readable PCD point cloud with x y z rgb");
    }
  }
  auto read = pointcloud::ReadPcd(file.string());
  switch (read.status) {
    case pointcloud::PcdStatus::kOk:
      return std::move(read.cloud);
    case pointcloud::PcdStatus::kMissingField:
      throw DataError(file, "", "the PCD has no field " + read.missing_field);
    case pointcloud::PcdStatus::kUnreadable:
      break;
  }
  throw DataError(file, "", "not a readable PCD point cloud with x y z rgb");
}

namespace {
// OctoMap's binary reader and writer report progress (" done.") with fprintf(stderr); a batch
// tool keeps stderr for errors, so file descriptor 2 points at /dev/null while they run (main
// thread only).
class MuteStderr {
 public:
  MuteStderr() {
    std::fflush(stderr);
    saved_ = ::dup(2);
    const int null = ::open("/dev/null", O_WRONLY);
    if (saved_ >= 0 && null >= 0) ::dup2(null, 2);
    if (null >= 0) ::close(null);
  }
  ~MuteStderr() {
    std::fflush(stderr);
    if (saved_ >= 0) {
      ::dup2(saved_, 2);
      ::close(saved_);
    }
  }
  MuteStderr(const MuteStderr&) = delete;
  MuteStderr& operator=(const MuteStderr&) = delete;

 private:
  int saved_ = -1;
};
}  // namespace

void WriteOctree(const std::filesystem::path& file, const octomap::OcTree& tree) {
  AtomicFile out(file);
  std::ofstream o(out.temp_path(), std::ios::binary);
  bool ok = false;
  {
    const MuteStderr mute;
    ok = tree.writeBinaryConst(o);
  }
  if (!ok || !o.flush()) {
    throw std::runtime_error(file.string() + ": cannot write the octree");
  }
  o.close();
  out.Commit();
}

std::unique_ptr<octomap::OcTree> ReadOctree(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw DataError(file, "", "missing or unreadable");
  auto tree = std::make_unique<octomap::OcTree>(0.1);
  bool ok = false;
  {
    const MuteStderr mute;
    ok = tree->readBinary(in);
  }
  if (!ok) throw DataError(file, "", "not an OctoMap binary (.bt) file");
  return tree;
}

}  // namespace headway::io
