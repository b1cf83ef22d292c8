#pragma once
// Loading a module (a shared library built beside the headway binary) on first use: the big
// third-party stacks that few commands need (PCL's readers with VTK; ROS's bag libraries with
// Python) stay out of every other command's start. A module exports one C function returning a
// table of functions whose first member is an `int abi`, which must equal the caller's (a stale
// module of another build is refused).

#include <string>

namespace headway::core {

struct PluginSpec {
  const char* file;        // e.g. "libheadway_pcl.so"
  const char* env;         // environment variable that may give its path
  const char* build_path;  // where the build tree put it
  const char* entry;       // the exported function's name
  int abi;
  const char* needed_for;  // for the message: "point-cloud files and filters"
};

struct LoadedPlugin {
  const void* table = nullptr;  // the entry function's table; null when none loaded
  std::string error;            // then: every place tried and why it failed
};

// Looks at $env, then beside the running executable, then in ../lib/headway beside it, then at
// build_path; the first module that loads and has the right abi wins (its handle stays open for
// the life of the process). Thread-safe; callers keep the result (a function-local static).
LoadedPlugin LoadPlugin(const PluginSpec& spec);

}  // namespace headway::core
