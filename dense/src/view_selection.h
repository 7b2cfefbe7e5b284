#pragma once
// Which source views each reference image is matched against, and the depth range it searches: from the
// tie points the images share, or, for a model without tie points, from where the cameras' optical axes
// converge (a point cloud of the cameras' common focus) and the overlap of the view frusta.

#include "dense_view.h"

#include <volchange/dense/densify.h>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace volchange::dense {

struct ViewNeighbourhood {
  std::vector<int> sources;  ///< best first
  double depth_min = 0.0;
  double depth_max = 0.0;
  std::string skip_reason;   ///< set when the image cannot be densified
};

/// Points where the optical axes of two cameras pass within a small distance of each other, in front of
/// both: a stand-in for tie points when the model has none.
std::vector<Eigen::Vector3d> axisConvergencePoints(const std::vector<DenseView>& views);

/// The neighbourhood of every view. \p points are the tie points (local frame); when fewer than a few
/// project into an image, its depth range comes from the axis convergence points (widened) and its
/// neighbours from the overlap of frusta sampled at that depth.
std::vector<ViewNeighbourhood> selectViews(const std::vector<DenseView>& views, const std::vector<Eigen::Vector3d>& points,
                                           const DensifyOptions& options);

}  // namespace volchange::dense
