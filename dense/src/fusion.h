#pragma once
// The geometric check of every depth against the source views' depth maps, and the fusion of the
// consistent ones into points: each surface point once, at the mean of the views that agree on it, with
// the reference's colour and normal and the number of agreeing views.

#include "dense_view.h"
#include "depth_map.h"
#include "lru_cache.h"
#include "view_selection.h"

#include <volchange/common/point_cloud.h>
#include <volchange/common/progress.h>
#include <volchange/dense/densify.h>

#include <vector>

namespace volchange::dense {

struct FusionResult {
  PointCloud cloud;  ///< local frame (shift zero); fields nx ny nz red green blue scalar_views
  std::vector<std::size_t> consistent_pixels;  ///< per view
};

/// Fuses the depth maps of the views with \p used true. \p depth_maps gives any view's map (an empty map
/// for an unused view); colours are read from the images, one reference at a time. Uses the consistency
/// thresholds, min_views and threads of \p options.
FusionResult fuseDepthMaps(const std::vector<DenseView>& views, const std::vector<ViewNeighbourhood>& neighbours,
                           const std::vector<bool>& used, LruCache<DepthMap>& depth_maps, const DensifyOptions& options,
                           const ProgressCallback& progress, const std::string& stage);

}  // namespace volchange::dense
