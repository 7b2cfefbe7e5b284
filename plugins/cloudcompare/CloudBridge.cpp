#include "CloudBridge.h"

#include <volchange/common/coordinate_shift.h>
#include <volchange/common/error.h>

#include <ccPointCloud.h>
#include <ccScalarField.h>

namespace qvolchange {

namespace {

Eigen::Vector3d globalPoint(const ccPointCloud& cloud, unsigned i) {
  const CCVector3d g = cloud.toGlobal3d(*cloud.getPoint(i));
  return {g.x, g.y, g.z};
}

template <typename T>
void setField(ccPointCloud& cloud, const char* name, const std::vector<T>& values) {
  int index = cloud.getScalarFieldIndexByName(name);
  if (index >= 0) cloud.deleteScalarField(index);
  index = cloud.addScalarField(name);
  if (index < 0) throw volchange::Error(std::string("not enough memory for the scalar field ") + name);
  CCLib::ScalarField* sf = cloud.getScalarField(index);
  for (unsigned i = 0; i < cloud.size(); ++i) sf->setValue(i, static_cast<ScalarType>(values[i]));
  sf->computeMinAndMax();
}

void showScore(ccPointCloud& cloud) {
  cloud.setCurrentDisplayedScalarField(cloud.getScalarFieldIndexByName("change_score"));
  cloud.showSF(true);
  cloud.prepareDisplayForRefresh();
}

ccPointCloud* voxelCloud(const volchange::ChangedVoxels& voxels, const ccPointCloud& frame,
                         const Eigen::Vector3d& shift) {
  auto cloud = std::make_unique<ccPointCloud>(QString("%1 - changed voxels").arg(frame.getName()));
  if (!cloud->reserve(static_cast<unsigned>(voxels.size())))
    throw volchange::Error("not enough memory for the changed voxels");
  std::vector<double> score, sign, size;
  for (const volchange::ChangedVoxel& v : voxels) {
    const Eigen::Vector3d g = v.center + shift;
    const CCVector3d local = frame.toLocal3d(CCVector3d(g.x(), g.y(), g.z()));
    cloud->addPoint(CCVector3::fromArray(local.u));
    score.push_back(v.score);
    sign.push_back(v.sign);
    size.push_back(v.size);
  }
  cloud->setGlobalShift(frame.getGlobalShift());
  cloud->setGlobalScale(frame.getGlobalScale());
  setField(*cloud, "change_score", score);
  setField(*cloud, "sign", sign);
  setField(*cloud, "voxel_size", size);
  cloud->setCurrentDisplayedScalarField(cloud->getScalarFieldIndexByName("sign"));
  cloud->showSF(true);
  cloud->setPointSize(4);
  return cloud.release();
}

}  // namespace

Eigen::Vector3d sharedShift(const ccPointCloud& reference) {
  if (reference.size() == 0) return Eigen::Vector3d::Zero();
  return volchange::ShiftPolicy::automatic().shiftFor(globalPoint(reference, 0));
}

volchange::PointCloud toVolchange(const ccPointCloud& cloud, const Eigen::Vector3d& shift) {
  volchange::PointCloud out;
  out.shift = shift;
  out.points.reserve(cloud.size());
  for (unsigned i = 0; i < cloud.size(); ++i) out.points.push_back((globalPoint(cloud, i) - shift).cast<float>());
  return out;
}

Outcome compareClouds(ccPointCloud& reference, ccPointCloud& target, const Parameters& parameters) {
  const Eigen::Vector3d shift = sharedShift(reference);
  const volchange::PointCloud ref = toVolchange(reference, shift);
  const volchange::PointCloud tgt = toVolchange(target, shift);

  const volchange::PairChange change = volchange::comparePair(ref, tgt, parameters);
  Outcome outcome;
  outcome.detection = change.detection;
  outcome.volume = change.volume;
  outcome.changed_voxels = change.voxels.size();
  setField(reference, "changed", change.reference_changed);
  setField(reference, "change_score", change.reference_scores);
  setField(target, "changed", change.target_changed);
  setField(target, "change_score", change.target_scores);
  showScore(reference);
  showScore(target);
  outcome.voxel_cloud = voxelCloud(change.voxels, reference, shift);
  return outcome;
}

QString volumeLine(const Outcome& o) {
  return QString("[qVolChange] removed %1 m3, added %2 m3 (grid %3 m, %4 changed voxels, %5 + %6 changed points)")
      .arg(o.volume.removed_m3, 0, 'f', 3)
      .arg(o.volume.added_m3, 0, 'f', 3)
      .arg(o.volume.grid_size, 0, 'f', 3)
      .arg(o.changed_voxels)
      .arg(o.detection.reference_changed)
      .arg(o.detection.target_changed);
}

}  // namespace qvolchange
