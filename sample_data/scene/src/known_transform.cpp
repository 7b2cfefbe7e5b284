#include <volchange/scene/known_transform.h>

#include "random_stream.h"

#include <Eigen/Geometry>

#include <cmath>

namespace volchange::scene {

SimilarityTransform SimilarityTransform::inverse() const {
  // x = pivot + R^T (x' - pivot - translation) / s, i.e. the same form about the same pivot.
  SimilarityTransform inv;
  inv.scale = 1.0 / scale;
  inv.rotation = rotation.transpose();
  inv.pivot = pivot;
  inv.translation = -inv.scale * (inv.rotation * translation);
  return inv;
}

Eigen::Matrix4d SimilarityTransform::matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = scale * rotation;
  m.topRightCorner<3, 1>() = pivot - scale * (rotation * pivot) + translation;
  return m;
}

double SimilarityTransform::rotationDegrees() const {
  return Eigen::AngleAxisd(rotation).angle() * 180.0 / M_PI;
}

SimilarityTransform randomDisplacement(std::uint32_t seed, double max_translation_m, double max_rotation_deg,
                                       double max_scale_change, const Bounds& bounds) {
  detail::RandomStream rng(seed, {0x6d6f7665ULL});
  auto signedMagnitude = [&](double max) { return (rng.uniform() < 0.5 ? -1.0 : 1.0) * rng.uniform(0.5, 1.0) * max; };
  SimilarityTransform t;
  t.pivot = bounds.empty ? Eigen::Vector3d::Zero() : Eigen::Vector3d(0.5 * (bounds.min + bounds.max));
  t.translation = rng.uniform(0.5, 1.0) * max_translation_m * rng.unitVector();
  const double deg = M_PI / 180.0;
  t.rotation = (Eigen::AngleAxisd(signedMagnitude(max_rotation_deg) * deg, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(signedMagnitude(max_rotation_deg) * deg, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(signedMagnitude(max_rotation_deg) * deg, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  t.scale = 1.0 + signedMagnitude(max_scale_change);
  return t;
}

void applyTransform(const SimilarityTransform& t, PointCloud& cloud) {
  // In the cloud's frame: x_local' = s R (x_local - p) + p + translation, with p = pivot - shift; the
  // shift cancels exactly, so no UTM-sized number meets a float.
  const Eigen::Vector3d p = t.pivot - cloud.shift;
  const Eigen::Matrix3d sr = t.scale * t.rotation;
  for (auto& x : cloud.points) x = (sr * (x.cast<double>() - p) + p + t.translation).cast<float>();
}

}  // namespace volchange::scene
