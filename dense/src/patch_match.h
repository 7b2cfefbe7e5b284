#pragma once
// Multi-view PatchMatch stereo for one reference image: a depth and a normal per pixel, the plane whose
// warped window best matches the source views. Random planes within the depth range, red/black
// propagation of the neighbours' planes, random refinement at shrinking scales; the cost of a plane is
// 1 - the bilateral-weighted NCC of the window in a source view, averaged over the best k sources.

#include "dense_view.h"
#include "depth_map.h"

#include <volchange/common/progress.h>

#include <opencv2/core.hpp>

#include <functional>
#include <vector>

namespace volchange::dense {

struct PatchMatchOptions {
  int iterations = 6;
  int best_k_views = 3;
  int window_radius = 4;
  int window_step = 2;
  double sigma_color = 12.0;
  double sigma_spatial = 3.0;
  double max_cost = 0.7;
  unsigned seed = 1;
  int threads = 0;
};

struct PatchMatchSource {
  const DenseView* view = nullptr;
  const cv::Mat* grey = nullptr;  ///< CV_32F at the view's working size
};

/// The depth map of \p ref (grey image \p ref_grey) against \p sources, searching z-depths in
/// [depth_min, depth_max]. Depths whose cost exceeds options.max_cost are 0. \p step is called on the
/// calling thread with the fraction done (it may throw to cancel).
DepthMap patchMatch(const DenseView& ref, const cv::Mat& ref_grey, const std::vector<PatchMatchSource>& sources,
                    double depth_min, double depth_max, const PatchMatchOptions& options,
                    const std::function<void(double)>& step = {});

}  // namespace volchange::dense
