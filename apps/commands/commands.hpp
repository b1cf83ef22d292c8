#pragma once
// Registration of the subcommands of the `headway` binary, one file each in apps/commands/.
// A command's callback throws io::DataError or std::invalid_argument on bad input; main()
// prints `headway <cmd>: <message>` and exits 1. Usage errors exit 2. A result that was written
// but is not to be trusted as it is (an optimisation that did not converge) throws NotConverged
// after writing: main prints it and exits 3.

#include <CLI/CLI.hpp>
#include <stdexcept>
#include <string>

namespace headway::apps {

constexpr int kExitNotConverged = 3;
struct NotConverged : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// For options stored unsigned (seeds, counts): CLI11 converts "-1" to 2^64 - 1 without a word,
// so a negative value is refused here, as a usage error naming the option.
inline CLI::Validator NonNegative() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double v = 0.0;
        if (!CLI::detail::lexical_cast(text, v) || !(v >= 0.0)) {
          return "must be a number >= 0, not " + text;
        }
        return {};
      },
      "NON-NEGATIVE");
}

void AddEvaluateCommand(CLI::App& root);
void AddSimulateCommand(CLI::App& root);
void AddImportCommand(CLI::App& root);
void AddExtractCommand(CLI::App& root);
void AddMatchCommand(CLI::App& root);
void AddOdometryCommand(CLI::App& root);
void AddOptimizeCommand(CLI::App& root);
void AddPoseCommand(CLI::App& root);
void AddLoopcloseCommand(CLI::App& root);
void AddOctreeCommand(CLI::App& root);
void AddProfileCommand(CLI::App& root);
void AddExportCommand(CLI::App& root);
void AddGridCommand(CLI::App& root);
void AddCostmapCommand(CLI::App& root);
void AddPlanCommand(CLI::App& root);
void AddRunCommand(CLI::App& root);
void AddBatchCommand(CLI::App& root);

// Every subcommand, in `headway --help` order (main and `run` use it).
void AddAllCommands(CLI::App& root);

}  // namespace headway::apps
