#pragma once
// Exact k-nearest-neighbour distances of a point cloud to itself on a uniform grid of cells, for
// the statistical outlier rule (filters.cpp). Internal to headway_pointcloud.

#include <cstddef>
#include <vector>

namespace headway::pointcloud::internal {

// For each of the m points in `xyz` (x y z of point i at 3i, 3i+1, 3i+2; metres, finite), the
// mean of the distances to its `mean_k` nearest other points: the square roots, in double and in
// ascending order, of the mean_k + 1 smallest squared distances to the points (itself included,
// the smallest, skipped), each squared distance computed in float as FLANN's L2_Simple does,
// (dx^2 + dy^2) + dz^2, and the sum divided by mean_k and rounded to float. These are the values
// of FLANN's exact k-d tree search, which PCL's StatisticalOutlierRemoval uses: the multiset of
// the smallest distances is unique, so which of two equally distant points is taken does not
// change the sum. Needs m > mean_k >= 1. The searches run on up to `threads` threads; the result
// does not depend on their number.
std::vector<float> MeanNeighbourDistances(const std::vector<float>& xyz, int mean_k,
                                          unsigned threads);

}  // namespace headway::pointcloud::internal
