// headway: offline positioning and roadway mapping for a roadheader from RGB-D and laser logs.

#include <CLI/CLI.hpp>
#include <iostream>
#include <stdexcept>

#include "commands/commands.hpp"
#include "headway/io/error.hpp"
#include "heap.hpp"

int main(int argc, char** argv) {
  headway::apps::SetUpHeap();
  CLI::App app{
      "Headway: visual positioning of a roadheader and roadway mapping from logged RGB-D and "
      "2D laser data.",
      "headway"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "headway 0.1.0");
  headway::apps::AddAllCommands(app);

  auto command_name = [&app]() {
    for (const auto* sub : app.get_subcommands()) return sub->get_name();
    return std::string("headway");
  };
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const headway::apps::NotConverged& e) {
    std::cerr << "headway " << command_name() << ": " << e.what() << "\n";
    return headway::apps::kExitNotConverged;
  } catch (const headway::io::DataError& e) {
    std::cerr << "headway " << command_name() << ": " << e.what() << "\n";
    return 1;
  } catch (const std::invalid_argument& e) {
    std::cerr << "headway " << command_name() << ": " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "headway " << command_name() << ": " << e.what() << "\n";
    return 1;
  }
  return 0;
}
