// headway costmap GRID.yaml --out WS: a costmap_2d-style cost map (static, obstacle and inflation
// layers) from a map_server grid; costmap.pgm/.yaml (raw costs) and costmap.png.

#include "headway/navigation/costmap.hpp"

#include <cstdio>
#include <filesystem>

#include "commands/commands.hpp"
#include "commands/footprint.hpp"
#include "commands/options_file.hpp"
#include "headway/pipeline/navigation.hpp"

namespace headway::apps {
namespace {

struct CostmapArgs {
  std::string grid, out, footprint, obstacles, config;
  double time = 0.0;
  navigation::CostmapOptions options;
  bool dump_config = false, quiet = false;
};

void Run(CostmapArgs& a) {
  if (!a.footprint.empty()) a.options.footprint = ParseFootprint(a.footprint);
  if (a.dump_config) return DumpOptions(a.options);
  if (a.grid.empty()) throw CLI::RequiredError("GRID.yaml");
  if (a.out.empty()) throw CLI::RequiredError("--out");
  const core::CostGrid costs = pipeline::Costmap({a.grid, a.out, a.obstacles, a.time, a.options});
  if (!a.quiet) {
    std::size_t lethal = 0, inscribed = 0, unknown = 0;
    for (auto v : costs.data()) {
      lethal += v == navigation::kLethal;
      inscribed += v == navigation::kInscribed;
      unknown += v == navigation::kUnknown;
    }
    std::printf(
        "costmap: %dx%d at %.2f m; %zu lethal, %zu inscribed, %zu unknown cells; inscribed "
        "radius %.2f m, circumscribed %.2f m\n",
        costs.width(), costs.height(), costs.resolution(), lethal, inscribed, unknown,
        navigation::InscribedRadius(a.options.footprint),
        navigation::CircumscribedRadius(a.options.footprint));
  }
}

}  // namespace

void AddCostmapCommand(CLI::App& root) {
  auto a = std::make_shared<CostmapArgs>();
  CLI::App* cmd = root.add_subcommand(
      "costmap",
      "Cost map with costmap_2d semantics (static, obstacle, inflation layers) from a map_server "
      "grid; writes costmap.pgm/.yaml (raw) and costmap.png");
  cmd->add_option("GRID.yaml", a->grid, "map_server grid (grid.yaml or octree_grid.yaml)");
  cmd->add_option("--out", a->out, "Output folder (a workspace records the stage)");
  cmd->add_option("--footprint", a->footprint,
                  "Body-frame polygon x1,y1;x2,y2;... metres (default the roadheader's 2.5 x 9 m)");
  cmd->add_option("--inflation-radius", a->options.inflation_radius, "Metres")
      ->capture_default_str();
  cmd->add_option("--cost-scaling", a->options.cost_scaling, "k in 252 exp(-k (d - r_in))")
      ->capture_default_str();
  cmd->add_option("--obstacles", a->obstacles, "obstacles.yaml: marked lethal at --time");
  cmd->add_option("--time", a->time, "Seconds: which obstacles are present")->capture_default_str();
  AddConfigOption(cmd, a->config, a->options, "YAML options (section costmap; see --dump-config)");
  cmd->add_flag("--dump-config", a->dump_config, "Print the options and exit");
  cmd->add_flag("-q,--quiet", a->quiet, "Print nothing on success");
  cmd->callback([a]() { Run(*a); });
}

}  // namespace headway::apps
