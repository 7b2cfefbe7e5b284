#include <volchange/filters/changed_voxel_cloud.h>

#include <volchange/common/error.h>

#include <cmath>

namespace volchange {

namespace {
const char* const kFields[] = {"size", "score", "depth", "sign"};

const ScalarField& required(const PointCloud& cloud, const std::string& name) {
  if (const ScalarField* f = cloud.field(name)) return *f;
  if (const ScalarField* f = cloud.field("scalar_" + name)) return *f;
  throw Error("the changed-voxel cloud has no field '" + name + "' (needs size, score, depth, sign)");
}
}  // namespace

PointCloud changedVoxelsToCloud(const ChangedVoxels& voxels, const Eigen::Vector3d& shift,
                                const std::string& field_prefix) {
  PointCloud cloud;
  cloud.shift = shift;
  for (const ChangedVoxel& v : voxels) cloud.points.push_back(v.center.cast<float>());
  ScalarField& size = cloud.addField(field_prefix + kFields[0], FieldType::Float64);
  ScalarField& score = cloud.addField(field_prefix + kFields[1], FieldType::Float64);
  ScalarField& depth = cloud.addField(field_prefix + kFields[2], FieldType::UInt8);
  ScalarField& sign = cloud.addField(field_prefix + kFields[3], FieldType::Int8);
  for (std::size_t i = 0; i < voxels.size(); ++i) {
    size.values[i] = voxels[i].size;
    score.values[i] = voxels[i].score;
    depth.values[i] = voxels[i].depth;
    sign.values[i] = voxels[i].sign;
  }
  return cloud;
}

ChangedVoxels changedVoxelsFromCloud(const PointCloud& cloud, const Eigen::Vector3d& shift) {
  const ScalarField& size = required(cloud, kFields[0]);
  const ScalarField& score = required(cloud, kFields[1]);
  const ScalarField& depth = required(cloud, kFields[2]);
  const ScalarField& sign = required(cloud, kFields[3]);
  ChangedVoxels voxels(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    ChangedVoxel& v = voxels[i];
    v.center = cloud.global(i) - shift;
    v.size = size.values[i];
    v.score = score.values[i];
    v.depth = static_cast<std::uint8_t>(depth.values[i]);
    v.sign = static_cast<std::int8_t>(sign.values[i]);
    if (!(v.size > 0.0) || (v.sign != -1 && v.sign != 1))
      throw Error("changed voxel " + std::to_string(i) + ": size must be > 0 and sign -1 or +1");
  }
  return voxels;
}

}  // namespace volchange
