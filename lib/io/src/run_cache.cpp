#include "headway/io/run_cache.hpp"

#include "headway/io/feature_io.hpp"

namespace headway::io {
namespace fs = std::filesystem;

const std::vector<core::FrameFeatures>& RunCache::Features(const fs::path& file) {
  const std::optional<FileState> now = StateOf(file);
  if (!now || !features_stamp_ || !(*now == *features_stamp_)) {
    features_stamp_.reset();
    features_ = ReadFeatures(file);  // throws on a missing or bad file
    features_stamp_ = now;
  }
  return features_;
}

const std::vector<core::FrameMatches>& RunCache::Matches(const fs::path& file) {
  const std::optional<FileState> now = StateOf(file);
  if (!now || !matches_stamp_ || !(*now == *matches_stamp_)) {
    matches_stamp_.reset();
    matches_ = ReadMatches(file);
    matches_stamp_ = now;
  }
  return matches_;
}

void RunCache::WriteFeatures(const fs::path& file, const std::vector<core::FrameFeatures>& frames) {
  features_stamp_.reset();
  io::WriteFeatures(file, frames);
  features_ = frames;
  features_stamp_ = StateOf(file);
}

void RunCache::WriteMatches(const fs::path& file, const std::vector<core::FrameMatches>& pairs) {
  matches_stamp_.reset();
  io::WriteMatches(file, pairs);
  matches_ = pairs;
  matches_stamp_ = StateOf(file);
}

void RunCache::DropFeatures() {
  features_stamp_.reset();
  matches_stamp_.reset();
  std::vector<core::FrameFeatures>().swap(features_);
  std::vector<core::FrameMatches>().swap(matches_);
}

}  // namespace headway::io
