#pragma once
// Shared by the stage commands: which workspace file a stage reads when the user names none.

#include <filesystem>

namespace headway::apps {

// The camera poses a map or report stage reads by default: the optimized `trajectory.txt` when
// the back end has run, else the front end's `odometry.txt`.
inline std::filesystem::path DefaultPosesFile(const std::filesystem::path& workspace) {
  return std::filesystem::exists(workspace / "trajectory.txt") ? workspace / "trajectory.txt"
                                                               : workspace / "odometry.txt";
}

}  // namespace headway::apps
