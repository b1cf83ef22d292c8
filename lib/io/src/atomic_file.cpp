#include "headway/io/atomic_file.hpp"

#include <unistd.h>

#include <atomic>
#include <fstream>
#include <stdexcept>

namespace headway::io {
namespace {

std::filesystem::path TempNameFor(const std::filesystem::path& target) {
  static std::atomic<unsigned> counter{0};
  // Hidden, in the same folder (so rename is atomic), unique per process and call.
  const std::string name = "." + target.filename().string() + ".tmp." + std::to_string(::getpid()) +
                           "." + std::to_string(counter++);
  return target.parent_path() / name;
}

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path target)
    : target_(std::move(target)), temp_(TempNameFor(target_)) {}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    std::error_code ignored;
    std::filesystem::remove(temp_, ignored);
  }
}

void AtomicFile::Commit() {
  std::error_code ec;
  std::filesystem::rename(temp_, target_, ec);
  if (ec) {
    throw std::runtime_error("cannot write " + target_.string() + ": " + ec.message());
  }
  committed_ = true;
}

void WriteAtomically(const std::filesystem::path& target,
                     const std::function<void(std::ostream&)>& write, bool binary) {
  AtomicFile file(target);
  {
    std::ofstream out(file.temp_path(), binary ? std::ios::binary : std::ios::out);
    if (!out) throw std::runtime_error("cannot open " + target.string() + " for writing");
    write(out);
    out.flush();
    if (!out) throw std::runtime_error("error while writing " + target.string());
  }
  file.Commit();
}

void WriteBytesAtomically(const std::filesystem::path& target,
                          const std::vector<unsigned char>& bytes) {
  WriteAtomically(
      target,
      [&](std::ostream& out) {
        out.write(reinterpret_cast<const char*>(bytes.data()),
                  static_cast<std::streamsize>(bytes.size()));
      },
      true);
}

}  // namespace headway::io
