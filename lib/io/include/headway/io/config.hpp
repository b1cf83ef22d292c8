#pragma once
// Options files: one YAML file, a section per stage mirroring its Options struct. A stage writes
// one template function that names every field once,
//
//   template <typename Io> void Fields(Io& io, MyOptions& o) {
//     io.Section("mystage"); io.Field("resolution", o.resolution); io.EndSection(); }
//
// and gets both a loader (ConfigReader: keys present override the defaults; a key that no Field
// names is an error naming file and line) and a dumper (ConfigWriter: --dump-config).

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace headway::io {

class ConfigReader {
 public:
  // Throws DataError when the file is unreadable, not YAML, or not a map.
  explicit ConfigReader(const std::filesystem::path& file);
  ~ConfigReader();
  ConfigReader(const ConfigReader&) = delete;
  ConfigReader& operator=(const ConfigReader&) = delete;

  // Enters a sub-map; a missing section reads nothing (defaults stay).
  void Section(const std::string& name);
  void EndSection();

  void Field(const std::string& key, double& value);
  void Field(const std::string& key, int& value);
  void Field(const std::string& key, std::uint64_t& value);
  void Field(const std::string& key, bool& value);
  void Field(const std::string& key, std::string& value);
  void Field(const std::string& key, std::vector<double>& value);
  // A list of records (`key: [{a: 1, b: 2}, ...]`), read through ListField: BeginList returns
  // how many items the file gives (or `current` when it has no such key); each item is read as
  // a section between BeginItem and EndItem.
  std::size_t BeginList(const std::string& key, std::size_t current);
  void BeginItem(std::size_t index);
  void EndItem() { EndSection(); }
  void EndList();

  // Throws DataError naming the first key (at any depth) that no Field or Section asked for.
  void Finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A whole-pipeline config (`headway run --config`): one top-level section per stage. Returns, per
// section present, the YAML text of a file holding only that section (for the stage's own
// --config). Throws DataError naming the file and line of a top-level key not in `sections`.
std::map<std::string, std::string> SplitConfigSections(const std::filesystem::path& file,
                                                       const std::vector<std::string>& sections);

class ConfigWriter {
 public:
  ConfigWriter();
  ~ConfigWriter();
  ConfigWriter(const ConfigWriter&) = delete;
  ConfigWriter& operator=(const ConfigWriter&) = delete;

  void Section(const std::string& name);
  void EndSection();
  void Field(const std::string& key, const double& value);
  void Field(const std::string& key, const int& value);
  void Field(const std::string& key, const std::uint64_t& value);
  void Field(const std::string& key, const bool& value);
  void Field(const std::string& key, const std::string& value);
  void Field(const std::string& key, const std::vector<double>& value);
  std::size_t BeginList(const std::string& key, std::size_t current);
  void BeginItem(std::size_t index);
  void EndItem();
  void EndList();

  // The YAML text written so far (sections must be closed).
  std::string Text() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Options as flat "section.key" -> text pairs, for the workspace manifest.
class ConfigFlattener {
 public:
  void Section(const std::string& name) { prefix_.push_back(name); }
  void EndSection() { prefix_.pop_back(); }
  void Field(const std::string& key, const double& value);
  void Field(const std::string& key, const int& value);
  void Field(const std::string& key, const std::uint64_t& value);
  void Field(const std::string& key, const bool& value);
  void Field(const std::string& key, const std::string& value);
  void Field(const std::string& key, const std::vector<double>& value);
  // Items as "key.0.field", "key.1.field", ...
  std::size_t BeginList(const std::string& key, std::size_t current) {
    prefix_.push_back(key);
    return current;
  }
  void BeginItem(std::size_t index) { prefix_.push_back(std::to_string(index)); }
  void EndItem() { prefix_.pop_back(); }
  void EndList() { prefix_.pop_back(); }
  const std::map<std::string, std::string>& values() const { return values_; }

 private:
  std::string Name(const std::string& key) const;
  std::vector<std::string> prefix_;
  std::map<std::string, std::string> values_;
};

// Loads `options` (and any further values its Fields take) from a YAML file: every key named
// by Fields, an unknown key an error naming its line.
template <typename... Options>
void LoadOptions(const std::filesystem::path& file, Options&... options) {
  ConfigReader reader(file);
  Fields(reader, options...);
  reader.Finish();
}

}  // namespace headway::io
