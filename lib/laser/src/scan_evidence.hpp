#pragma once
// What a scan's own geometry can tell the front end: which returns carry a normal (the evidence
// the fused front end matches on), and how well the scan pins its position in each direction
// (what front_end.fuse: auto decides by).

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "headway/core/scan.hpp"
#include "headway/laser/slam.hpp"

namespace headway::laser::internal {

// Keeps the returns (laser frame, beam order, `beam_increment` radians apart) that have a normal
// (ScanNormals at front_end.max_incidence) and returns their normals; a normal whose returns lie
// farther from their line than front_end.normal_fit_ratio times the scan's median line fit (one
// fitted across a niche's or a corner's edge) is zero: the return is still matched, but it is
// no evidence of direction.
std::vector<Eigen::Vector2d> KeepReturnsWithNormals(std::vector<Eigen::Vector2d>* points,
                                                    double beam_increment,
                                                    const FrontEndOptions& front_end);

// How many independent returns' worth of evidence the scan's normals give along the direction
// they pin least: the smallest eigenvalue of sum(n n^T), the normals counted as at most
// `effective_points` independent returns (as the fused front end counts a match). A return on
// a wall pins the position across the wall to its range noise; below one return's worth, the
// scan alone pins that direction no better than a single return does.
double WeakestDirectionReturns(const std::vector<Eigen::Vector2d>& normals,
                               double effective_points);

// Of `scans`, how many pin some direction by less than one return's worth on their own
// geometry (WeakestDirectionReturns < 1), with the options' range limits and normals; the scans
// shared among `threads` threads.
struct GeometryCensus {
  std::size_t scans = 0, degenerate = 0;
};
GeometryCensus CountDegenerateScans(const std::vector<core::LaserScan>& scans,
                                    const SlamOptions& options, int threads = 1);

}  // namespace headway::laser::internal
