#pragma once
// Builds the simulated roadway's triangles: the swept cross-section (with a T junction where
// asked), the face and the far end, roof bolts, cable tray, conveyor, equipment and rocks.

#include <cstdint>
#include <vector>

#include "headway/sim/motion.hpp"
#include "headway/sim/options.hpp"
#include "headway/sim/scene.hpp"

namespace headway::sim::internal {

// Triangles in the gravity-aligned roadway frame W of `midline` (origin at the machine's start).
std::vector<Triangle> BuildRoadwayTriangles(const Midline& midline, const RoadwayOptions& options,
                                            std::uint64_t seed);

}  // namespace headway::sim::internal
