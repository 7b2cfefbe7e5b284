#include <volchange/filters/pair_change.h>

#include <volchange/common/error.h>

#include <cmath>

namespace volchange {

VolumeFromChangedVoxels::MeasuredErrors measuredErrors(const HierarchicalOctreeComparator::Summary& d) {
  // Medians of |distance| to a plane: 0.6745 sigma for a normal spread.
  constexpr double kMedianOfAbsoluteNormal = 0.6744897501960817;
  VolumeFromChangedVoxels::MeasuredErrors e;
  if (!(d.own_plane_median > 0.0)) return e;
  const double beyond2 = d.stable_plane_median * d.stable_plane_median - d.own_plane_median * d.own_plane_median;
  e.registration_sigma_m = beyond2 > 0.0 ? std::sqrt(beyond2) / kMedianOfAbsoluteNormal : 0.0;
  e.point_noise_m = d.own_plane_median / std::sqrt(2.0) / kMedianOfAbsoluteNormal;  // the two dates' in quadrature
  return e;
}

PairChange comparePair(const PointCloud& reference, const PointCloud& target, const PairChangeOptions& options,
                       const DetectionDone& detection_done) {
  if (reference.shift != target.shift)
    throw Error("the reference and the target must share one shift (re-express the target with setShift)");
  std::string why;
  if (!options.IsValid(&why)) throw Error(why);
  PairChange r;
  HierarchicalOctreeComparator comparator;
  comparator.setOptions(options.detection);
  comparator.setReferenceCloud(reference);
  comparator.setTargetCloud(target);
  r.detection = comparator.compute();
  r.voxels = comparator.finestChangedVoxels();
  r.reference_changed = comparator.referenceChanged();
  r.target_changed = comparator.targetChanged();
  r.reference_scores = comparator.referenceScores();
  r.target_scores = comparator.targetScores();
  if (detection_done) detection_done(r);

  VolumeFromChangedVoxels volume;
  volume.setOptions(options.volume);
  volume.setReferenceCloud(reference);
  volume.setTargetCloud(target);
  volume.setChangedVoxels(r.voxels);
  volume.setMeasuredErrors(measuredErrors(r.detection));
  r.volume = volume.compute();
  return r;
}

}  // namespace volchange
