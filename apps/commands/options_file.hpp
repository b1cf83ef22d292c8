#pragma once
// Shared by the stage commands: load a stage's Options from --config (unknown keys are errors),
// dump them for --dump-config, flatten them for the manifest.

#include <iostream>
#include <map>
#include <string>

#include "headway/io/config.hpp"

namespace headway::apps {

template <typename Options>
void LoadOptions(const std::string& config, Options& options) {
  if (config.empty()) return;
  io::ConfigReader reader(config);
  Fields(reader, options);
  reader.Finish();
}

template <typename Options>
void DumpOptions(Options options) {
  io::ConfigWriter writer;
  Fields(writer, options);
  std::cout << writer.Text();
}

template <typename Options>
std::map<std::string, std::string> FlattenOptions(Options options) {
  io::ConfigFlattener flat;
  Fields(flat, options);
  return flat.values();
}

}  // namespace headway::apps
