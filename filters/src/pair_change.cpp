#include <volchange/filters/pair_change.h>

#include <volchange/common/error.h>

namespace volchange {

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
  r.volume = volume.compute();
  return r;
}

}  // namespace volchange
