#include "headway/io/run_cache.hpp"

#include "headway/io/feature_io.hpp"

namespace headway::io {
namespace fs = std::filesystem;

namespace {

// What `kept` holds while `file` keeps its state, else `read(file)` (its errors) kept.
template <typename Kept, typename Read>
const auto& Through(Kept& kept, const fs::path& file, Read read) {
  const std::optional<FileState> now = StateOf(file);
  if (!now || !kept.state || !(*now == *kept.state)) {
    kept.state.reset();
    kept.value = read(file);
    kept.state = now;
  }
  return kept.value;
}

// `write(file, value)`, then `value` kept with the file's new state.
template <typename Kept, typename Value, typename Write>
void WriteThrough(Kept& kept, const fs::path& file, const Value& value, Write write) {
  kept.state.reset();
  write(file, value);
  kept.value = value;
  kept.state = StateOf(file);
}

}  // namespace

const std::vector<core::FrameFeatures>& RunCache::Features(const fs::path& file) {
  return Through(features_, file, [](const fs::path& f) { return ReadFeatures(f); });
}

const std::vector<core::FrameMatches>& RunCache::Matches(const fs::path& file) {
  return Through(matches_, file, [](const fs::path& f) { return ReadMatches(f); });
}

void RunCache::WriteFeatures(const fs::path& file, const std::vector<core::FrameFeatures>& frames) {
  WriteThrough(features_, file, frames,
               [](const fs::path& f, const auto& v) { io::WriteFeatures(f, v); });
}

void RunCache::WriteMatches(const fs::path& file, const std::vector<core::FrameMatches>& pairs) {
  WriteThrough(matches_, file, pairs,
               [](const fs::path& f, const auto& v) { io::WriteMatches(f, v); });
}

void RunCache::DropFeatures() {
  features_ = {};
  matches_ = {};
}

}  // namespace headway::io
