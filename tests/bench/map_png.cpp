// headway_map_png MAP.yaml OUT.png [SCALE]: a map_server map as a PNG (occupancy grey levels),
// downscaled by SCALE (default 1) for viewing.

#include <iostream>
#include <string>

#include "headway/io/atomic_file.hpp"
#include "headway/io/image_io.hpp"
#include "headway/io/map_server.hpp"
#include "headway/render/map_images.hpp"

int main(int argc, char** argv) {
  using namespace headway;
  if (argc < 3) {
    std::cerr << "usage: headway_map_png MAP.yaml OUT.png [SCALE]\n";
    return 2;
  }
  try {
    core::OccupancyGrid g = io::ReadOccupancyMap(argv[1]);
    const int s = argc > 3 ? std::stoi(argv[3]) : 1;
    if (s > 1) {
      // Keep a cell occupied if any cell it covers is: thin walls stay visible.
      core::OccupancyGrid small(g.width() / s, g.height() / s, g.resolution() * s, g.origin(),
                                core::kUnknownOccupancy);
      for (int y = 0; y < small.height(); ++y)
        for (int x = 0; x < small.width(); ++x) {
          std::int8_t v = core::kUnknownOccupancy;
          for (int dy = 0; dy < s; ++dy)
            for (int dx = 0; dx < s; ++dx) v = std::max(v, g.at(x * s + dx, y * s + dy));
          small.at(x, y) = v;
        }
      g = small;
    }
    io::WriteBytesAtomically(argv[2], io::EncodePicture(render::RenderOccupancy(g)));
  } catch (const std::exception& e) {
    std::cerr << "headway_map_png: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
