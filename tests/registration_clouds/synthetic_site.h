#pragma once
// Small generated sites with exactly known geometry and change, for the cloud-alignment tests: ground,
// box buildings with flat roofs, and per date the buildings that were demolished (with a rubble heap
// in their place), so that every point carries its "lies in changed space" truth.

#include <volchange/common/point_cloud.h>
#include <volchange/registration/similarity_transform.h>

#include <cstdint>
#include <vector>

namespace volchange::test {

struct SiteOptions {
  std::uint32_t seed = 7;
  double spacing = 0.25;   ///< mean sample spacing, m
  double noise = 0.02;     ///< Gaussian along the surface normal, m
  double size = 60.0;      ///< ground is size x size m
  bool buildings = true;   ///< false: ground only
  double undulation = 0.4; ///< amplitude of the ground's gentle waves, m; 0 with no buildings: a plane
  bool demolished = false; ///< the date after demolition: the two large buildings gone, rubble heaps instead
  Eigen::Vector3d origin{512000.0, 5403000.0, 120.0};
};

struct Site {
  PointCloud cloud;                   ///< global = points + shift (shift = origin)
  std::vector<std::uint8_t> changed;  ///< 1 = lies in space that differs between the two dates
};

Site makeSite(const SiteOptions& options);

/// Applies \p global (on global coordinates) to every point, keeping the cloud's shift; written
/// independently of the library's applyTransform so that it can check it.
void transformGlobal(PointCloud& cloud, const registration::SimilarityTransform& global);

/// The similarity that moves a cloud by \p translation and rotates it by (roll, pitch, yaw) degrees about
/// \p centre (global coordinates): what a GPS-georeferenced date is off by.
registration::SimilarityTransform displacement(const Eigen::Vector3d& centre, const Eigen::Vector3d& translation,
                                               double roll, double pitch, double yaw, double scale = 1.0);

/// Translation error (m, at \p centre) and rotation error (degrees) of \p estimate against \p truth.
struct TransformError {
  double translation = 0.0;
  double rotation_degrees = 0.0;
  double scale = 0.0;
};
TransformError compare(const registration::SimilarityTransform& estimate, const registration::SimilarityTransform& truth,
                       const Eigen::Vector3d& centre);

}  // namespace volchange::test
