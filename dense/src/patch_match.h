#pragma once
// Multi-view PatchMatch stereo for one reference image: a depth and a normal per pixel, the plane whose
// warped window best matches the source views. Random planes within the depth range, red/black
// propagation of the neighbours' planes, random refinement at shrinking scales; the cost of a plane is
// 1 - the bilateral-weighted NCC of the window in a source view, averaged over the best k sources; the
// window's step grows per pixel where the texture is coarse (DensifyOptions::ncc_max_window_scale).

#include "dense_view.h"
#include "depth_map.h"

#include <volchange/dense/densify.h>

#include <opencv2/core.hpp>

#include <functional>
#include <vector>

namespace volchange::dense {

struct PatchMatchSource {
  const DenseView* view = nullptr;
  const cv::Mat* grey = nullptr;  ///< CV_32F at the view's working size
};

/// The depth map of \p ref (grey image \p ref_grey) against \p sources, searching z-depths in
/// [depth_min, depth_max], with the PatchMatch options of \p options (iterations, views, window, seed,
/// threads). Depths whose cost exceeds options.max_photometric_cost are 0. \p step is called on the
/// calling thread with the fraction done (it may throw to cancel).
DepthMap patchMatch(const DenseView& ref, const cv::Mat& ref_grey, const std::vector<PatchMatchSource>& sources,
                    double depth_min, double depth_max, const DensifyOptions& options,
                    const std::function<void(double)>& step = {});

}  // namespace volchange::dense
