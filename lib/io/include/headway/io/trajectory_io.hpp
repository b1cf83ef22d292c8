#pragma once
// TUM trajectories (`timestamp tx ty tz qx qy qz qw`) and keyframe lists (`frame_index timestamp`).

#include <filesystem>
#include <vector>

#include "headway/core/relation.hpp"
#include "headway/core/trajectory.hpp"

namespace headway::io {

// Reads a TUM trajectory; lines in any order come out sorted by stamp. Throws DataError on a
// line with the wrong field count, a non-number or non-finite value, a zero quaternion, or a
// stamp that repeats; an empty file is an empty trajectory.
core::Trajectory ReadTumTrajectory(const std::filesystem::path& file);
// Stamps with 6 decimals, translations and quaternions with 9.
void WriteTumTrajectory(const std::filesystem::path& file, const core::Trajectory& trajectory);

using core::KeyframeEntry;
std::vector<KeyframeEntry> ReadKeyframes(const std::filesystem::path& file);
void WriteKeyframes(const std::filesystem::path& file, const std::vector<KeyframeEntry>& keyframes);

// Relations files: lines `t1 t2 x y z roll pitch yaw` (metres, radians;
// R = Rz(yaw) Ry(pitch) Rx(roll)), the format of the Freiburg relation files.
std::vector<core::Relation> ReadRelations(const std::filesystem::path& file);
void WriteRelations(const std::filesystem::path& file,
                    const std::vector<core::Relation>& relations);

}  // namespace headway::io
