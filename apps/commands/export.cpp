// headway export WS --las FILE --ply FILE: the dense cloud for survey software, LAS 1.4 (point
// format 7: xyz, RGB, GPS time = the stamp of the nearest frame) and binary PLY with colours, in
// the mine survey frame when `pose --control` fitted one, else the map frame.

#include <cstdio>

#include "commands/commands.hpp"
#include "headway/pipeline/survey.hpp"

namespace headway::apps {
namespace {

struct ExportArgs {
  std::string workspace, las, ply, frame = "auto";
  bool quiet = false;
};

void Run(const ExportArgs& a) {
  if (a.workspace.empty()) throw CLI::RequiredError("WS");
  const pipeline::ExportReport r = pipeline::Export({a.workspace, a.las, a.ply, a.frame});
  if (!a.quiet) {
    std::printf("export: %zu points in the %s frame%s%s%s%s\n", r.points, r.frame.c_str(),
                a.las.empty() ? "" : " to ", a.las.c_str(), a.ply.empty() ? "" : " and ",
                a.ply.c_str());
  }
}

}  // namespace

void AddExportCommand(CLI::App& root) {
  auto a = std::make_shared<ExportArgs>();
  CLI::App* cmd = root.add_subcommand(
      "export",
      "The dense cloud for survey software: LAS 1.4 (point format 7) and binary PLY with "
      "colours, in the mine survey frame when `pose --control` fitted one");
  cmd->add_option("WS", a->workspace, "Workspace (after octree: cloud.pcd)");
  cmd->add_option("--las", a->las, "LAS 1.4 file to write");
  cmd->add_option("--ply", a->ply, "Binary PLY file to write");
  cmd->add_option("--frame", a->frame,
                  "auto (mine when WS/control_fit.txt exists, else map), map or mine")
      ->check(CLI::IsMember({"auto", "map", "mine"}))
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", a->quiet, "Print nothing on success");
  cmd->callback([a]() { Run(*a); });
}

}  // namespace headway::apps
