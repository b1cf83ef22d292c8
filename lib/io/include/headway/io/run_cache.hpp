#pragma once
// What one process keeps decoded between the stages it runs (`headway run`), so that each input
// is decoded once: the depth images (DepthCache) and the workspace's features and matches. A
// stage given no cache reads its files; its outputs are the same either way.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <vector>

#include "headway/core/features.hpp"
#include "headway/io/file_state.hpp"
#include "headway/io/sequence_frames.hpp"

namespace headway::io {

class RunCache {
 public:
  explicit RunCache(std::size_t depth_budget_bytes) : depth(depth_budget_bytes) {}

  DepthCache depth;

  // What `file` (features.hwf, matches.hwm) holds: kept from the last read or write of it while
  // the file keeps the state it had then (file_state.hpp), else read (ReadFeatures,
  // ReadMatches, with their errors) and kept. A 600-frame sequence's features.hwf is 38 MB and
  // takes about 0.15 s to read, and match, odometry and loopclose each read it. The reference
  // stays valid until the next call for the same kind of file or DropFeatures.
  const std::vector<core::FrameFeatures>& Features(const std::filesystem::path& file);
  const std::vector<core::FrameMatches>& Matches(const std::filesystem::path& file);
  // WriteFeatures / WriteMatches, and keeps what was written.
  void WriteFeatures(const std::filesystem::path& file,
                     const std::vector<core::FrameFeatures>& frames);
  void WriteMatches(const std::filesystem::path& file,
                    const std::vector<core::FrameMatches>& pairs);
  // Forgets the features and matches (after the last stage that reads them).
  void DropFeatures();

 private:
  // A file's contents as kept, with the file's state when they were (file_state.hpp).
  template <typename T>
  struct Kept {
    std::optional<FileState> state;
    T value;
  };
  Kept<std::vector<core::FrameFeatures>> features_;
  Kept<std::vector<core::FrameMatches>> matches_;
};

}  // namespace headway::io
