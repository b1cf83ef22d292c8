#pragma once
// Registration of the subcommands of the `headway` binary, one file each in apps/commands/.
// A command's callback throws io::DataError or std::invalid_argument on bad input; main()
// prints `headway <cmd>: <message>` and exits 1. Usage errors exit 2.

#include <CLI/CLI.hpp>

namespace headway::apps {

void AddEvaluateCommand(CLI::App& root);
void AddSimulateCommand(CLI::App& root);
void AddExtractCommand(CLI::App& root);
void AddMatchCommand(CLI::App& root);
void AddOdometryCommand(CLI::App& root);
void AddOptimizeCommand(CLI::App& root);
void AddPoseCommand(CLI::App& root);
void AddLoopcloseCommand(CLI::App& root);
void AddOctreeCommand(CLI::App& root);
void AddGridCommand(CLI::App& root);
void AddCostmapCommand(CLI::App& root);
void AddPlanCommand(CLI::App& root);
void AddRunCommand(CLI::App& root);
void AddBatchCommand(CLI::App& root);

// Every subcommand, in `headway --help` order (main and `run` use it).
void AddAllCommands(CLI::App& root);

}  // namespace headway::apps
