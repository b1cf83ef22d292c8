#pragma once
// Shared by the stage commands: load a stage's Options from --config (unknown keys are errors),
// dump them for --dump-config.

#include <CLI/CLI.hpp>
#include <functional>
#include <iostream>
#include <string>

#include "headway/io/config.hpp"

namespace headway::apps {

template <typename Options>
void LoadOptions(const std::string& config, Options& options) {
  if (!config.empty()) io::LoadOptions(config, options);
}

// --config FILE: `load(FILE)` runs as soon as the option is parsed, before any other option's
// value is stored, so that the order is defaults < config file < flags wherever --config stands
// on the command line (a flag given explicitly always wins over the file).
inline CLI::Option* AddConfigOption(CLI::App* cmd, std::string& config,
                                    std::function<void(const std::string&)> load,
                                    const std::string& help) {
  return cmd
      ->add_option_function<std::string>(
          "--config",
          [&config, load](const std::string& file) {
            config = file;
            load(file);
          },
          help)
      ->trigger_on_parse();
}
template <typename Options>
CLI::Option* AddConfigOption(CLI::App* cmd, std::string& config, Options& options,
                             const std::string& help) {
  return AddConfigOption(
      cmd, config, [&options](const std::string& file) { LoadOptions(file, options); }, help);
}

template <typename Options>
void DumpOptions(Options options) {
  io::ConfigWriter writer;
  Fields(writer, options);
  std::cout << writer.Text();
}

}  // namespace headway::apps
