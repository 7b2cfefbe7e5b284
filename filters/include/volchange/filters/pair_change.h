#pragma once
/// \file
/// Stage 2 then stage 3 on one pair of dates: the change detector, then the volumes of its finest changed
/// voxels. The one place where `volchange detect`, `volchange series` and the plugins get their result, so
/// that all of them give the same answer for the same clouds and options.
///
/// \code
///   volchange::PairChangeOptions options;                 // defaults chosen from the data
///   volchange::PairChange change = volchange::comparePair(reference, target, options);
///   double removed = change.volume.removed_m3;
/// \endcode

#include <volchange/filters/hierarchical_octree_comparator.h>
#include <volchange/filters/volume_from_changed_voxels.h>

#include <cstdint>
#include <functional>
#include <vector>

namespace volchange {

struct PairChangeOptions {
  HierarchicalOctreeComparator::Options detection;
  VolumeFromChangedVoxels::Options volume;
  bool IsValid(std::string* error) const { return detection.IsValid(error) && volume.IsValid(error); }
};

struct PairChange {
  HierarchicalOctreeComparator::Summary detection;
  VolumeFromChangedVoxels::Summary volume;
  ChangedVoxels voxels;  ///< finest changed voxels, in the local frame of the clouds' shared shift
  std::vector<std::uint8_t> reference_changed, target_changed;  ///< one per point
  std::vector<float> reference_scores, target_scores;           ///< one per point
};

/// Called once the detector is done, before the volumes are computed, with everything but `volume` filled:
/// a caller can write the per-point results while the volumes are computed.
using DetectionDone = std::function<void(const PairChange&)>;

/// The pair's errors that the detector's spread shows (1 sigma, m), for the volumes' intervals: the vertical
/// misregistration, the stable surfaces' distances to the other date's planes beyond their own noise
/// (Summary::stable_plane_median against own_plane_median, in quadrature), and each date's point noise (the
/// own spread, the two dates' shared alike); 0 where it measured none (plane distance given, too few planes;
/// the misregistration also when most of the scene changed). comparePair passes them to the volumes.
VolumeFromChangedVoxels::MeasuredErrors measuredErrors(const HierarchicalOctreeComparator::Summary& detection);

/// \p reference and \p target must share one shift. Throws volchange::Error on invalid options or input.
PairChange comparePair(const PointCloud& reference, const PointCloud& target, const PairChangeOptions& options,
                       const DetectionDone& detection_done = {});

}  // namespace volchange
