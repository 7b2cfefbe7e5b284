#pragma once
/// \file
/// The accuracy and completeness of a dense cloud of a rendered scene (registration/synthetic_uav_block.h),
/// whose surfaces are known exactly: what the tests and bench_densify measure against issue 19's bars
/// (median distance <= 0.5 GSD, >= 90% of the visible textured surface within 2 GSD).
///
/// \code
///   auto truth = visibleSurfaceSamples(scene, cameras, 8, 3);
///   DenseAccuracy a = measureDenseAccuracy(cloud, scene, truth, 2.0 * gsd);
/// \endcode

#include <volchange/common/point_cloud.h>
#include <volchange/registration/synthetic_uav_block.h>

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace volchange::dense {

/// Distance from \p X to the nearest surface of \p scene (its boxes' faces and the ground square at z = 0).
double distanceToSurface(const registration::SyntheticScene& scene, const Eigen::Vector3d& X);

/// Surface points seen unoccluded and in frame by at least \p min_views of \p cameras: the first surface
/// hit by the ray of every \p stride -th pixel (in both directions) of every camera.
std::vector<Eigen::Vector3d> visibleSurfaceSamples(const registration::SyntheticScene& scene,
                                                   const std::vector<registration::SyntheticCamera>& cameras,
                                                   int stride, int min_views);

struct DenseAccuracy {
  std::size_t points = 0;
  double median_distance = 0.0;  ///< of the cloud's points to the true surface
  double p90_distance = 0.0;
  std::size_t truth_samples = 0;
  /// Fraction of the truth samples with a cloud point within the tolerance.
  double completeness = 0.0;
};

/// \p cloud's points (global coordinates) against \p scene, and the coverage of \p truth_samples
/// within \p tolerance.
DenseAccuracy measureDenseAccuracy(const PointCloud& cloud, const registration::SyntheticScene& scene,
                                   const std::vector<Eigen::Vector3d>& truth_samples, double tolerance);

}  // namespace volchange::dense
