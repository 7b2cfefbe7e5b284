#include <volchange/registration/similarity_transform.h>

#include <volchange/common/error.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace volchange::registration {

namespace {
constexpr double kDegPerRad = 180.0 / M_PI;
}

const char* transformModelName(TransformModel model) {
  return model == TransformModel::Similarity ? "similarity" : "rigid";
}

TransformModel parseTransformModel(const std::string& text) {
  if (text == "rigid") return TransformModel::Rigid;
  if (text == "similarity") return TransformModel::Similarity;
  throw Error("unknown transform model '" + text + "' (expected rigid or similarity)");
}

SimilarityTransform SimilarityTransform::operator*(const SimilarityTransform& first) const {
  SimilarityTransform out;
  out.scale = scale * first.scale;
  out.rotation = rotation * first.rotation;
  // Re-orthonormalise so that long chains of compositions do not drift away from SO(3).
  out.rotation = Eigen::Quaterniond(out.rotation).normalized().toRotationMatrix();
  out.translation = scale * (rotation * first.translation) + translation;
  return out;
}

SimilarityTransform SimilarityTransform::inverse() const {
  SimilarityTransform out;
  out.scale = 1.0 / scale;
  out.rotation = rotation.transpose();
  out.translation = -(out.scale * (out.rotation * translation));
  return out;
}

Eigen::Matrix4d SimilarityTransform::matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = scale * rotation;
  m.topRightCorner<3, 1>() = translation;
  return m;
}

SimilarityTransform SimilarityTransform::fromMatrix(const Eigen::Matrix4d& m) {
  if (!m.allFinite()) throw Error("transform matrix has a non-finite entry");
  if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9)
    throw Error("transform matrix: the last row must be 0 0 0 1");
  const Eigen::Matrix3d a = m.topLeftCorner<3, 3>();
  const double det = a.determinant();
  if (det <= 0.0) throw Error("transform matrix: the 3x3 block is a reflection or singular");
  SimilarityTransform out;
  out.scale = std::cbrt(det);
  out.rotation = a / out.scale;
  if ((out.rotation.transpose() * out.rotation - Eigen::Matrix3d::Identity()).norm() > 1e-6)
    throw Error("transform matrix: the 3x3 block is not a scaled rotation (it shears or scales unevenly)");
  out.rotation = Eigen::Quaterniond(out.rotation).normalized().toRotationMatrix();
  out.translation = m.topRightCorner<3, 1>();
  return out;
}

SimilarityTransform SimilarityTransform::rebased(const Eigen::Vector3d& in_origin,
                                                 const Eigen::Vector3d& out_origin) const {
  SimilarityTransform out = *this;
  // Grouped so that the two large terms cancel before they meet the small translation.
  out.translation = (scale * (rotation * in_origin) - out_origin) + translation;
  return out;
}

double SimilarityTransform::rotationAngleDegrees() const {
  return Eigen::AngleAxisd(Eigen::Quaterniond(rotation).normalized()).angle() * kDegPerRad;
}

Eigen::Vector3d SimilarityTransform::eulerAnglesDegrees() const {
  const Eigen::Matrix3d& r = rotation;
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  const double roll = std::atan2(r(2, 1), r(2, 2));
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  return Eigen::Vector3d(roll, pitch, yaw) * kDegPerRad;
}

Eigen::Matrix3d SimilarityTransform::rotationFromEulerDegrees(double roll, double pitch, double yaw) {
  using Eigen::AngleAxisd;
  return (AngleAxisd(yaw / kDegPerRad, Eigen::Vector3d::UnitZ()) *
          AngleAxisd(pitch / kDegPerRad, Eigen::Vector3d::UnitY()) *
          AngleAxisd(roll / kDegPerRad, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

}  // namespace volchange::registration
