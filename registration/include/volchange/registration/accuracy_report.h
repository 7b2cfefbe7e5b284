#pragma once
/// \file
/// What `volchange accuracy` writes: the statistics as JSON, an error map (the cloud with a `distance`
/// field and a diverging colour ramp), and a histogram of the signed distances as SVG.

#include <volchange/common/point_cloud.h>
#include <volchange/registration/point_to_plane_accuracy.h>

#include <string>
#include <vector>

namespace volchange::registration {

/// {"points", "measured", "outside", "signed": {...}, "absolute": {...}, "offset_removed", "offset"}.
void writeAccuracyJson(const std::string& path, const PointToPlaneAccuracy::Summary& summary);

/// The cloud (all its fields, its shift) plus `distance` (float, NaN where not measured) and
/// red/green/blue: blue below, white at 0, red above, saturating at +-\p saturation metres
/// (0: the 95th percentile of |distance|). Unmeasured points are grey. Any format writeCloud knows.
void writeErrorMap(const std::string& path, const PointCloud& cloud, const std::vector<double>& distances,
                   double saturation = 0.0);

/// A histogram of the finite \p distances over [-r, r] (r: the 99th percentile of |distance|), with
/// mean, std and RMS in the caption. Written atomically.
void writeHistogramSvg(const std::string& path, const std::vector<double>& distances,
                       const PointToPlaneAccuracy::Summary& summary, int bins = 60);

}  // namespace volchange::registration
