#pragma once
// The workspace manifest, WS/manifest.yaml: written by `extract`, extended by every stage. It is
// how a stage finds its sequence and camera, and how `run` knows a stage is up to date.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "headway/io/sequence.hpp"

namespace headway::io {

constexpr int kManifestVersion = 1;

struct StageRecord {
  std::map<std::string, std::string> options;  // option name -> value as text
  std::map<std::string, std::string> inputs;   // input file (as given) -> FileChecksum
  std::vector<std::string> outputs;            // files written, relative to the workspace
  std::string finished;                        // UTC time, ISO 8601
};

struct Manifest {
  std::filesystem::path sequence;  // absolute path of the sequence folder
  CameraConfig camera;
  std::map<std::string, StageRecord> stages;  // by stage name ("extract", "match", ...)
};

// `<crc32 hex>-<size in bytes>` of a file's contents; throws DataError when unreadable. Kept
// for the life of the process while the file keeps its inode, size and modification time (a
// file replaced by renaming, as every output here is, gets a new inode): read once per state.
std::string FileChecksum(const std::filesystem::path& file);
// Current UTC time as 2026-12-12T11:19:09Z.
std::string UtcNow();

std::filesystem::path ManifestPath(const std::filesystem::path& workspace);
// Throws DataError when WS/manifest.yaml is missing (naming the command that makes it) or bad.
Manifest ReadManifest(const std::filesystem::path& workspace);
void WriteManifest(const std::filesystem::path& workspace, const Manifest& manifest);

// The workspace's sequence, read again (its files as the manifest's camera describes them).
Sequence ReadWorkspaceSequence(const Manifest& manifest);

// Records a finished stage in WS/manifest.yaml: options, checksums of the inputs (paths
// relative to the workspace where they lie inside it), outputs, time.
void RecordStage(const std::filesystem::path& workspace, const std::string& stage,
                 const std::map<std::string, std::string>& options,
                 const std::vector<std::filesystem::path>& inputs,
                 const std::vector<std::string>& outputs);

// Throws DataError naming `output` when the stage that wrote it recorded a workspace input whose
// contents changed since (e.g. matches.hwm after extract ran again): a stale output is never
// read as if it belonged to the new input. Outputs of a stage the manifest does not record pass.
void RequireCurrent(const std::filesystem::path& workspace, const Manifest& manifest,
                    const std::string& stage, const std::string& output);

}  // namespace headway::io
