#pragma once
// A regular file's identity and state: device, inode, size and modification time. Two equal
// states mean the same contents for any file Headway writes, since it replaces a file by
// renaming a new one (another inode) over it; what is kept decoded or checksummed for a file is
// kept for its state.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <tuple>

namespace headway::io {

struct FileState {
  std::uint64_t device = 0, inode = 0, size = 0;
  std::int64_t mtime_ns = 0;
  bool operator==(const FileState& o) const {
    return std::tie(device, inode, size, mtime_ns) ==
           std::tie(o.device, o.inode, o.size, o.mtime_ns);
  }
  bool operator<(const FileState& o) const {
    return std::tie(device, inode, size, mtime_ns) <
           std::tie(o.device, o.inode, o.size, o.mtime_ns);
  }
};

// nullopt when `file` is missing or not a regular file.
std::optional<FileState> StateOf(const std::filesystem::path& file);

}  // namespace headway::io
