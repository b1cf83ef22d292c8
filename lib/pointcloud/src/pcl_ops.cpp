#include "headway/pointcloud/pcl_ops.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "plugin_api.hpp"

namespace headway::pointcloud {
namespace {

constexpr const char* kPluginFile = "libheadway_pcl.so";

std::vector<std::filesystem::path> Candidates() {
  std::vector<std::filesystem::path> paths;
  if (const char* env = std::getenv("HEADWAY_PCL_PLUGIN"); env != nullptr && *env != '\0') {
    paths.emplace_back(env);
  }
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    paths.push_back(exe.parent_path() / kPluginFile);
    paths.push_back(exe.parent_path() / ".." / "lib" / "headway" / kPluginFile);
  }
  const std::filesystem::path built(HEADWAY_PCL_PLUGIN_BUILD_PATH);
  if (std::find(paths.begin(), paths.end(), built) == paths.end()) paths.push_back(built);
  return paths;
}

// Loads the plugin once (thread-safe: a function-local static); throws on every call if none
// of the candidates loads.
const PluginApi& Plugin() {
  struct Loaded {
    const PluginApi* api = nullptr;
    std::string error;
  };
  static const Loaded loaded = [] {
    Loaded l;
    std::string tried;
    for (const auto& path : Candidates()) {
      if (!std::filesystem::exists(path)) {
        tried += (tried.empty() ? " " : "; ") + path.string() + " missing";
        continue;
      }
      void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (handle == nullptr) {
        const char* why = ::dlerror();
        tried += (tried.empty() ? " " : "; ") + path.string() + ": " +
                 (why != nullptr ? why : "cannot load");
        continue;
      }
      using Entry = const PluginApi* (*)();
      auto entry = reinterpret_cast<Entry>(::dlsym(handle, kPluginEntryPoint));
      const PluginApi* api = entry != nullptr ? entry() : nullptr;
      if (api == nullptr || api->abi != kPluginAbi) {
        tried += (tried.empty() ? " " : "; ") + path.string() +
                 " is not this build's Headway PCL plugin";
        ::dlclose(handle);
        continue;
      }
      l.api = api;  // the handle stays open for the life of the process
      return l;
    }
    l.error =
        std::string("cannot load the PCL plugin ") + kPluginFile +
        " (point-cloud files and filters need it; set HEADWAY_PCL_PLUGIN to its path); tried" +
        tried;
    return l;
  }();
  if (loaded.api == nullptr) throw std::runtime_error(loaded.error);
  return *loaded.api;
}

}  // namespace

bool SavePlyBinary(const std::string& file, const ColorCloud& cloud) {
  return Plugin().save_ply(file.c_str(), cloud) == 0;
}

PcdRead ReadPcd(const std::string& file) {
  PcdRead r;
  const char* missing = nullptr;
  const int status = Plugin().read_pcd(file.c_str(), r.cloud, &missing);
  if (status == 0) {
    r.status = PcdStatus::kOk;
  } else if (status == 2) {
    r.status = PcdStatus::kMissingField;
    r.missing_field = missing != nullptr ? missing : "";
  }
  return r;
}

ColorCloud VoxelGridWithPcl(const ColorCloud::ConstPtr& in, float leaf) {
  ColorCloud out;
  if (Plugin().voxel_grid(in, leaf, out) != 0) {
    throw std::runtime_error("PCL's voxel-grid filter failed");
  }
  return out;
}

ColorCloud RemoveStatisticalOutliersWithPcl(const ColorCloud::ConstPtr& in, int mean_k,
                                            double stddev_mul) {
  ColorCloud out;
  if (Plugin().outlier_removal_pcl(in, mean_k, stddev_mul, out) != 0) {
    throw std::runtime_error("PCL's statistical outlier removal failed");
  }
  return out;
}

void LoadPlugin() {
  try {
    Plugin();
  } catch (const std::runtime_error&) {
    // Kept: the first function that needs the plugin throws it.
  }
}

}  // namespace headway::pointcloud
