#pragma once
/// \file
/// How well one cloud sits on another: for each point, the distance to the plane through its N nearest
/// reference points, and the statistics the registration literature reports (mean, standard deviation,
/// median, 95th percentile, RMS). On unchanged surfaces this is the registration accuracy of two dates;
/// against a LiDAR reference it is the reconstruction accuracy.
///
/// \code
///   volchange::registration::PointToPlaneAccuracy accuracy;
///   accuracy.options().neighbours = 12;
///   accuracy.options().remove_offset = true;     // measure shape, not the systematic shift
///   accuracy.setInputCloud(photogrammetry);
///   accuracy.setReferenceCloud(lidar);
///   const auto summary = accuracy.compute();
///   std::cout << summary.FullReport();
///   const std::vector<double>& d = accuracy.distances();   // NaN where a point was not measured
/// \endcode

#include <volchange/common/point_cloud.h>
#include <volchange/common/progress.h>
#include <volchange/registration/similarity_transform.h>

#include <cstddef>
#include <string>
#include <vector>

namespace volchange::registration {

/// Statistics of a set of distances; every field 0 for an empty set.
struct DistanceStatistics {
  std::size_t count = 0;
  double mean = 0.0;
  double std = 0.0;     ///< sample standard deviation (n - 1)
  double median = 0.0;
  double p95 = 0.0;     ///< 95th percentile (linear interpolation between order statistics)
  double rms = 0.0;
  double min = 0.0;
  double max = 0.0;
  static DistanceStatistics of(std::vector<double> values);
};

class PointToPlaneAccuracy {
 public:
  struct Options {
    /// Reference points per plane. More average the reference's noise away but round off edges and
    /// corners; fewer follow detail but carry the reference's noise into every distance.
    int neighbours = 12;
    /// Remove the systematic offset first: a robust rigid point-to-plane fit of the cloud onto the
    /// reference (what the paper does before its Table 2), reported in Summary::offset.
    bool remove_offset = false;
    /// Only points inside this box (global coordinates) are measured; empty = all.
    Bounds region;
    ProgressCallback progress;
    bool IsValid(std::string* error) const;
  };

  struct Summary {
    std::size_t points = 0;            ///< of the input cloud
    std::size_t measured = 0;          ///< with a distance
    std::size_t outside = 0;           ///< left out by the region or the indices
    /// Along the reference plane's normal, positive on the side facing a viewpoint high above the
    /// reference (above ground and roofs, outside the walls around the centre): a date lying 3 cm too
    /// high on flat ground has a mean of +0.03.
    DistanceStatistics signed_distance;
    DistanceStatistics absolute_distance;  ///< |distance|
    bool offset_removed = false;
    SimilarityTransform offset;        ///< cloud -> reference, local frame of the reference (if removed)
    double seconds = 0.0;
    std::string BriefReport() const;
    std::string FullReport() const;
  };

  Options& options() { return options_; }
  void setOptions(const Options& options) { options_ = options; }
  /// Kept by reference until compute().
  void setInputCloud(const PointCloud& cloud) { cloud_ = &cloud; }
  void setReferenceCloud(const PointCloud& reference) { reference_ = &reference; }
  /// Measures only these points of the input cloud (e.g. the stable ones); empty = all.
  void setIndices(std::vector<std::size_t> indices) { indices_ = std::move(indices); }

  /// Throws volchange::Error on empty clouds, invalid options or a region holding no point.
  Summary compute();

  /// One per input point: the signed point-to-plane distance (m), NaN where not measured.
  const std::vector<double>& distances() const { return distances_; }

 private:
  Options options_;
  const PointCloud* cloud_ = nullptr;
  const PointCloud* reference_ = nullptr;
  std::vector<std::size_t> indices_;
  std::vector<double> distances_;
};

}  // namespace volchange::registration
