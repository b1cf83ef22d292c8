#pragma once
// Binary feature (.hwf) and match (.hwm) files (docs/formats.md, "Binary files"): 8-byte magic,
// uint32 version, uint64 record count, then fixed-size little-endian records.

#include <filesystem>
#include <vector>

#include "headway/core/features.hpp"

namespace headway::io {

constexpr std::uint32_t kFeatureFormatVersion = 1;
constexpr std::uint32_t kMatchFormatVersion = 1;

// Throws DataError naming the file and record on a wrong magic or version, a truncated file,
// impossible counts or trailing bytes.
std::vector<core::FrameFeatures> ReadFeatures(const std::filesystem::path& file);
void WriteFeatures(const std::filesystem::path& file,
                   const std::vector<core::FrameFeatures>& frames);

std::vector<core::FrameMatches> ReadMatches(const std::filesystem::path& file);
void WriteMatches(const std::filesystem::path& file, const std::vector<core::FrameMatches>& pairs);

}  // namespace headway::io
