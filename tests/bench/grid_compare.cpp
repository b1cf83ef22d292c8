// headway_grid_compare REFERENCE.yaml MAP.yaml: cell agreement of two map_server grids in the same
// frame. Prints the share of cells known in both whose class (occupied >= 65 / free <= 19) agrees,
// and the share of the reference's occupied cells that MAP holds occupied within one cell.

#include <cstdio>
#include <iostream>

#include "headway/io/map_server.hpp"

int main(int argc, char** argv) {
  using namespace headway;
  if (argc < 3) {
    std::cerr << "usage: headway_grid_compare REFERENCE.yaml MAP.yaml\n";
    return 2;
  }
  try {
    const core::OccupancyGrid ref = io::ReadOccupancyMap(argv[1]);
    const core::OccupancyGrid map = io::ReadOccupancyMap(argv[2]);
    auto cls = [](std::int8_t v) { return v < 0 ? -1 : v >= 65 ? 1 : v <= 19 ? 0 : -1; };
    std::size_t both = 0, agree = 0, occupied = 0, found = 0;
    for (int y = 0; y < ref.height(); ++y) {
      for (int x = 0; x < ref.width(); ++x) {
        const int a = cls(ref.at(x, y));
        if (a < 0) continue;
        const auto c = map.CellOf(ref.CenterOf(x, y));
        const int b = c ? cls(map.at(c->x(), c->y())) : -1;
        if (b >= 0) {
          ++both;
          agree += a == b;
        }
        if (a == 1) {
          ++occupied;
          bool near = false;
          for (int dy = -1; dy <= 1 && !near; ++dy)
            for (int dx = -1; dx <= 1 && !near; ++dx) {
              const auto n = map.CellOf(ref.CenterOf(x + dx, y + dy));
              near = n && cls(map.at(n->x(), n->y())) == 1;
            }
          found += near;
        }
      }
    }
    std::printf(
        "cells_known_in_both: %zu\ncell_agreement_pct: %.2f\n"
        "reference_occupied: %zu\noccupied_within_one_cell_pct: %.2f\n",
        both, 100.0 * agree / std::max<std::size_t>(1, both), occupied,
        100.0 * found / std::max<std::size_t>(1, occupied));
  } catch (const std::exception& e) {
    std::cerr << "headway_grid_compare: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
