#pragma once
// Private helpers for YAML files read with yaml-cpp: load with file-and-line errors, typed reads
// that name the key, and a check that every key of a map was understood.

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "headway/core/pose.hpp"
#include "headway/io/error.hpp"

namespace headway::io::internal {

// A YAML file's text (a UTF-8 byte order mark dropped); throws DataError naming the file when it
// cannot be opened, holds a NUL byte or passes 64 MiB.
std::string ReadYamlText(const std::filesystem::path& file);
// `text` (read from `file`) parsed; throws DataError with the file and line on a syntax error or
// a key repeated within a map.
YAML::Node LoadYamlText(const std::filesystem::path& file, const std::string& text);
// Both.
YAML::Node LoadYamlFile(const std::filesystem::path& file);

// Line (1-based) of a node in its file, for messages.
std::size_t LineOf(const YAML::Node& node);

class YamlMap {
 public:
  // Throws DataError unless `node` is a map.
  YamlMap(const std::filesystem::path& file, const YAML::Node& node, std::string context);

  bool Has(const std::string& key) const;
  YAML::Node Get(const std::string& key) const;  // throws when missing
  double Double(const std::string& key) const;
  double Double(const std::string& key, double fallback) const;
  long long Int(const std::string& key) const;
  long long Int(const std::string& key, long long fallback) const;
  std::string String(const std::string& key) const;
  std::string String(const std::string& key, const std::string& fallback) const;
  std::vector<double> Doubles(const std::string& key) const;
  // A pose as [tx, ty, tz, qx, qy, qz, qw].
  core::Pose3 Pose(const std::string& key) const;

  // Throws DataError naming the first key that no accessor asked for.
  void RejectUnknownKeys() const;
  [[noreturn]] void Fail(const YAML::Node& at, const std::string& what) const;

  const std::filesystem::path& file() const { return file_; }

 private:
  YAML::Node Read(const std::string& key) const;
  std::string Name(const std::string& key) const;

  std::filesystem::path file_;
  YAML::Node node_;
  std::string context_;
  mutable std::set<std::string> used_;
};

// Emits [tx, ty, tz, qx, qy, qz, qw] in flow style.
void EmitPose(YAML::Emitter& out, const core::Pose3& pose);
void EmitDoubles(YAML::Emitter& out, const std::vector<double>& values);

}  // namespace headway::io::internal
