#pragma once
// Exact k-nearest-neighbour distances of a point cloud to itself on a uniform grid of cells, for
// the statistical outlier rule (filters.cpp). Internal to headway_pointcloud.

#include <cstddef>

namespace headway::pointcloud::internal {

// For each of the m points at `xyz` (x y z of point i at 3i, 3i+1, 3i+2; metres, finite), the
// mean of the distances to its `mean_k` nearest other points, written to mean[i]: the square
// roots, in double and in ascending order, of the mean_k + 1 smallest squared distances to the
// points (itself included, the smallest, skipped), each squared distance computed in float as
// FLANN's L2_Simple does, (dx^2 + dy^2) + dz^2, and the sum divided by mean_k and rounded to
// float. These are the values of FLANN's exact k-d tree search, which PCL's
// StatisticalOutlierRemoval uses: the multiset of the smallest distances is unique, so which of
// two equally distant points is taken does not change the sum. With m <= mean_k (or mean_k < 1)
// every mean is 0; a cloud of 2^32 points or more throws std::length_error. The searches run on up
// to `threads` threads; the result does not depend on their number.
void MeanNeighbourDistances(const float* xyz, std::size_t m, int mean_k, unsigned threads,
                            float* mean);

}  // namespace headway::pointcloud::internal
