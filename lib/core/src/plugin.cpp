#include "headway/core/plugin.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <vector>

namespace headway::core {
namespace {

std::vector<std::filesystem::path> Candidates(const PluginSpec& spec) {
  std::vector<std::filesystem::path> paths;
  if (const char* env = std::getenv(spec.env); env != nullptr && *env != '\0') {
    paths.emplace_back(env);
  }
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    paths.push_back(exe.parent_path() / spec.file);
    paths.push_back(exe.parent_path() / ".." / "lib" / "headway" / spec.file);
  }
  const std::filesystem::path built(spec.build_path);
  if (std::find(paths.begin(), paths.end(), built) == paths.end()) paths.push_back(built);
  return paths;
}

}  // namespace

LoadedPlugin LoadPlugin(const PluginSpec& spec) {
  LoadedPlugin loaded;
  std::string tried;
  auto note = [&](const std::filesystem::path& path, const std::string& why) {
    tried += (tried.empty() ? " " : "; ") + path.string() + why;
  };
  for (const auto& path : Candidates(spec)) {
    if (!std::filesystem::exists(path)) {
      note(path, " missing");
      continue;
    }
    void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      const char* why = ::dlerror();
      note(path, std::string(": ") + (why != nullptr ? why : "cannot load"));
      continue;
    }
    using Entry = const void* (*)();
    auto entry = reinterpret_cast<Entry>(::dlsym(handle, spec.entry));
    const void* table = entry != nullptr ? entry() : nullptr;
    if (table == nullptr || *static_cast<const int*>(table) != spec.abi) {
      note(path, " is not this build's module");
      ::dlclose(handle);
      continue;
    }
    loaded.table = table;  // the handle stays open for the life of the process
    return loaded;
  }
  loaded.error = std::string("cannot load ") + spec.file + " (" + spec.needed_for +
                 " need it; set " + spec.env + " to its path); tried" + tried;
  return loaded;
}

}  // namespace headway::core
