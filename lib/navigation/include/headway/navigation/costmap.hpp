#pragma once
// Navigation cost maps with ROS costmap_2d semantics: a static layer from a map_server grid, an
// obstacle layer from obstacle lists, and the inflation layer, merged on one master grid.
//
// Costs: 0 free, 1..252 inflated, 253 inscribed (the footprint's inscribed circle touches an
// obstacle), 254 lethal, 255 unknown. Map frame, the grid in its XY plane.

#include <Eigen/Core>
#include <vector>

#include "headway/core/grid.hpp"
#include "headway/core/roadway.hpp"

namespace headway::navigation {

constexpr std::uint8_t kFree = 0;
constexpr std::uint8_t kInscribed = 253;
constexpr std::uint8_t kLethal = 254;
constexpr std::uint8_t kUnknown = 255;

// The roadheader's footprint of DESIGN.md in the body frame (X right, Y forward): X in
// [-1.25, 1.25] m, Y in [-4.5, 4.5] m.
std::vector<Eigen::Vector2d> DefaultFootprint();
// Radii of a footprint polygon about the body origin: inscribed = distance to the nearest edge,
// circumscribed = distance to the farthest vertex (costmap_2d's calculateMinAndMaxDistances).
double InscribedRadius(const std::vector<Eigen::Vector2d>& footprint);
double CircumscribedRadius(const std::vector<Eigen::Vector2d>& footprint);

struct CostmapOptions {
  std::vector<Eigen::Vector2d> footprint = DefaultFootprint();
  double inflation_radius = 3.0;  // metres from obstacles that inflation reaches
  double cost_scaling = 3.0;      // k in 252 exp(-k (d - r_inscribed)), per metre
  int lethal_threshold = 100;     // occupancy (percent) at or above which a cell is lethal
  bool track_unknown = true;      // unknown cells stay 255 (else free)
  bool inflate_unknown = false;   // costmap_2d's inflate_unknown

  // Throws nothing; `why` gets the first reason they are invalid.
  bool IsValid(std::string* why) const;
};

template <typename Io>
void Fields(Io& io, CostmapOptions& o) {
  io.Section("costmap");
  io.Field("inflation_radius", o.inflation_radius);
  io.Field("cost_scaling", o.cost_scaling);
  io.Field("lethal_threshold", o.lethal_threshold);
  io.Field("track_unknown", o.track_unknown);
  io.Field("inflate_unknown", o.inflate_unknown);
  io.EndSection();
}

// costmap_2d's InflationLayer::computeCost for a distance in metres.
std::uint8_t InflatedCost(double distance, double inscribed_radius, double cost_scaling);

// Static layer: occupancy >= lethal_threshold -> 254, unknown -> 255 (or 0), else 0.
core::CostGrid StaticLayer(const core::OccupancyGrid& map, const CostmapOptions& options);

// The obstacles present at time t (appear <= t < vanish, moved by velocity * (t - appear)) marked
// lethal on the master grid.
void MarkObstacles(const std::vector<core::Obstacle>& obstacles, double t, core::CostGrid& master);

// Inflation layer over the master grid's lethal cells, merged as costmap_2d does: the maximum of
// layers, except that an unknown cell takes the inflated cost only when it is >= inscribed (or > 0
// with inflate_unknown).
void Inflate(const CostmapOptions& options, core::CostGrid& master);

// Static layer + obstacles at time t + inflation.
core::CostGrid BuildCostmap(const core::OccupancyGrid& map,
                            const std::vector<core::Obstacle>& obstacles, double t,
                            const CostmapOptions& options);

// A map-frame polygon of an obstacle at time t (a circle as a 16-gon); empty when absent.
std::vector<Eigen::Vector2d> ObstacleOutline(const core::Obstacle& obstacle, double t);

}  // namespace headway::navigation
