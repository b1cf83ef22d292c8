#pragma once
// Output files appear complete or not at all: writers write to a temporary name in the same folder
// and rename it over the target when everything is written.

#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace headway::io {

// A temporary file beside `target`, renamed onto it by Commit() and removed otherwise: by the
// destructor, and by a SIGINT/SIGTERM/SIGHUP handler (installed on first use) that removes every
// live temporary and then dies of the signal. Throws std::runtime_error when the target exists
// and is not a regular file (a device, a FIFO, a folder, a symbolic link): never replaced.
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // Where to write; for libraries that take a file name (PCL, OctoMap, OpenCV).
  const std::filesystem::path& temp_path() const { return temp_; }
  const std::filesystem::path& target() const { return target_; }
  // Renames the temporary file onto the target; throws std::runtime_error on failure.
  void Commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  bool committed_ = false;
  int slot_ = -1;  // in the signal handler's list
};

// Removes the temporaries (`.NAME.tmp.PID.N`) in `dir` whose writing process is gone (a run
// killed hard, SIGKILL or power loss); returns how many. Process ids are this machine's: a
// workspace written from two machines at once (a shared network folder) is not supported.
int SweepStaleTemporaries(const std::filesystem::path& dir);

// Removes the folders `PREFIX<PID>` in `dir` whose process is gone: the temporary output folders
// of a simulate or import killed by a signal (a signal handler cannot remove a folder safely).
// Returns how many.
int RemoveStaleFolders(const std::filesystem::path& dir, const std::string& prefix);

// Writes `target` through a stream, atomically; throws std::runtime_error naming the file on an
// I/O failure (the target is left as it was).
void WriteAtomically(const std::filesystem::path& target,
                     const std::function<void(std::ostream&)>& write, bool binary = false);
void WriteBytesAtomically(const std::filesystem::path& target,
                          const std::vector<unsigned char>& bytes);

}  // namespace headway::io
