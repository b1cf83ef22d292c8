#pragma once
// Binary feature (.hwf) and match (.hwm) files (docs/formats.md, "Binary files"): 8-byte magic,
// uint32 version, uint64 record count, then fixed-size little-endian records.

#include <filesystem>
#include <vector>

#include "headway/core/features.hpp"
#include "headway/core/vocabulary.hpp"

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

// Vocabulary files (.hwv): magic HWVOCB\0\1, uint32 version, uint32 branching, uint32 levels,
// uint64 node count, per node: uint8[32] centroid, int32 first child, int32 word; uint64 word
// count, float32 idf per word.
constexpr std::uint32_t kVocabularyFormatVersion = 1;
core::Vocabulary ReadVocabulary(const std::filesystem::path& file);
void WriteVocabulary(const std::filesystem::path& file, const core::Vocabulary& vocabulary);

}  // namespace headway::io
