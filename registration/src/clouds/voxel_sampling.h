#pragma once
// Thinning a surface cloud to a working resolution, deterministically (sorted voxel keys, no hashing
// order), and the spacing measurements the defaults are derived from.

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace volchange::registration::detail {

/// One point per occupied voxel of edge \p voxel: the member nearest the voxel's centroid. Real samples
/// rather than centroids, so that a fit on them sees the data's own noise. Indices ascending.
std::vector<std::size_t> voxelRepresentatives(const std::vector<Eigen::Vector3f>& points, double voxel);

/// The centroid of every occupied voxel, in ascending voxel-key order. Averaging flattens the noise of a
/// surface, which makes these good anchors for the planes a point-to-plane fit measures against.
std::vector<Eigen::Vector3f> voxelCentroids(const std::vector<Eigen::Vector3f>& points, double voxel);

/// Number of occupied voxels of edge \p voxel.
std::size_t occupiedVoxelCount(const std::vector<Eigen::Vector3f>& points, double voxel);

/// The voxel edge that leaves about \p target_count occupied voxels (never less than \p min_voxel).
double voxelForCount(const std::vector<Eigen::Vector3f>& points, std::size_t target_count, double min_voxel);

/// Median distance from a point to its nearest neighbour, over an evenly strided subset of at most
/// \p max_probes points, on \p threads threads (0: all cores; the same whatever the number). 0 for fewer
/// than two points.
double medianSpacing(const std::vector<Eigen::Vector3f>& points, int threads = 0, std::size_t max_probes = 20000);

}  // namespace volchange::registration::detail
