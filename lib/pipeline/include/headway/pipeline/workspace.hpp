#pragma once
// What the pipeline's stages share about a workspace: the default poses file and the options
// as the manifest records them.

#include <filesystem>
#include <map>
#include <string>

#include "headway/io/config.hpp"

namespace headway::pipeline {

// The camera poses a map or report stage reads by default: the optimized `trajectory.txt` when
// the back end has run, else the front end's `odometry.txt`.
inline std::filesystem::path DefaultPosesFile(const std::filesystem::path& workspace) {
  return std::filesystem::exists(workspace / "trajectory.txt") ? workspace / "trajectory.txt"
                                                               : workspace / "odometry.txt";
}

// A stage's options as `key: value` pairs, for the manifest.
template <typename Options>
std::map<std::string, std::string> FlattenOptions(Options options) {
  io::ConfigFlattener flat;
  Fields(flat, options);
  return flat.values();
}

}  // namespace headway::pipeline
