#include <volchange/registration/triangulation.h>

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>

namespace volchange::registration {

namespace {
bool solveLinear(const ImageBlock& block, const std::vector<Observation>& obs, Eigen::Vector3d* X) {
  Eigen::MatrixXd A(2 * obs.size(), 4);
  for (std::size_t k = 0; k < obs.size(); ++k) {
    const auto& im = block.images[obs[k].image];
    const Eigen::Vector2d n = block.intrinsicsOf(obs[k].image).undistortToNormalized(block.measured(obs[k]));
    Eigen::Matrix<double, 3, 4> P;
    P.leftCols<3>() = im.pose.rotation();
    P.col(3) = im.pose.translation();
    A.row(2 * k) = n.x() * P.row(2) - P.row(0);
    A.row(2 * k + 1) = n.y() * P.row(2) - P.row(1);
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::Vector4d h = svd.matrixV().col(3);
  if (std::abs(h(3)) < 1e-14) return false;
  *X = h.head<3>() / h(3);
  return X->allFinite();
}

double maxAngleDeg(const ImageBlock& block, const std::vector<Observation>& obs, const Eigen::Vector3d& X) {
  double best = 0.0;
  for (std::size_t a = 0; a < obs.size(); ++a)
    for (std::size_t b = a + 1; b < obs.size(); ++b) {
      const Eigen::Vector3d ra = (X - block.images[obs[a].image].pose.centre()).normalized();
      const Eigen::Vector3d rb = (X - block.images[obs[b].image].pose.centre()).normalized();
      best = std::max(best, std::acos(std::clamp(ra.dot(rb), -1.0, 1.0)));
    }
  return best * 180.0 / M_PI;
}
}  // namespace

bool triangulatePoint(const ImageBlock& block, const TriangulationOptions& options, TiePoint* point,
                      const std::vector<char>* use) {
  std::vector<Observation> obs;
  for (const auto& o : point->observations) {
    const bool usable = use ? (*use)[o.image] != 0 : block.images[o.image].registered;
    if (usable) obs.push_back(o);
  }
  if (obs.size() < 2) return false;
  Eigen::Vector3d X;
  // Two rounds: a wrong match in a long track pulls the linear solution, dropping its observation and
  // solving again recovers the point from the others.
  for (int round = 0; round < 2; ++round) {
    if (!solveLinear(block, obs, &X)) return false;
    std::vector<Observation> inliers;
    for (const auto& o : obs)
      if (block.reprojectionError(o, X) <= options.max_error_px) inliers.push_back(o);
    if (inliers.size() == obs.size()) break;
    if (inliers.size() < 2) return false;
    obs = std::move(inliers);
  }
  for (const auto& o : obs) {
    if (block.images[o.image].pose.toCamera(X).z() <= 0.0) return false;
    if (!(block.reprojectionError(o, X) <= options.max_error_px)) return false;
  }
  if (maxAngleDeg(block, obs, X) < options.min_angle_deg) return false;
  point->position = X;
  return true;
}

int triangulateTracks(ImageBlock& block, const TriangulationOptions& options, const std::vector<char>* use) {
  int n = 0;
  for (auto& p : block.points) {
    if (p.triangulated) continue;
    if (triangulatePoint(block, options, &p, use)) {
      p.triangulated = true;
      ++n;
    }
  }
  return n;
}

double maxTriangulationAngleDeg(const ImageBlock& block, const TiePoint& point) {
  std::vector<Observation> obs;
  for (const auto& o : point.observations)
    if (block.images[o.image].registered) obs.push_back(o);
  return maxAngleDeg(block, obs, point.position);
}

int removeNarrowPoints(ImageBlock& block, double min_angle_deg) {
  int n = 0;
  for (auto& p : block.points) {
    if (!p.triangulated || maxTriangulationAngleDeg(block, p) >= min_angle_deg) continue;
    p.triangulated = false;
    ++n;
  }
  return n;
}

}  // namespace volchange::registration
