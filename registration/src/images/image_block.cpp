#include <volchange/registration/image_block.h>

#include <cmath>
#include <limits>

namespace volchange::registration {

double ImageBlock::reprojectionError(const Observation& o, const Eigen::Vector3d& X) const {
  Eigen::Vector2d uv;
  if (!intrinsicsOf(o.image).project(images[o.image].pose, X, &uv)) return std::numeric_limits<double>::infinity();
  return (uv - measured(o)).norm();
}

std::vector<int> ImageBlock::adjustablePoints() const {
  std::vector<int> out;
  for (int p = 0; p < static_cast<int>(points.size()); ++p) {
    if (!points[p].triangulated) continue;
    int n = 0;
    bool free_observation = false;
    for (const auto& o : points[p].observations) {
      n += images[o.image].registered ? 1 : 0;
      free_observation |= images[o.image].registered && !images[o.image].fixed;
    }
    // A point seen only by fixed images cannot move a free parameter: leaving it out keeps the
    // adjustment of a new date as small as the new date.
    if (n >= 2 && free_observation) out.push_back(p);
  }
  return out;
}

int ImageBlock::removeObservationsOver(double max_error_px) {
  int removed = 0;
  for (auto& p : points) {
    if (!p.triangulated) continue;
    std::vector<Observation> kept;
    int registered = 0;
    for (const auto& o : p.observations) {
      if (images[o.image].registered && !(reprojectionError(o, p.position) <= max_error_px)) {
        ++removed;
        continue;
      }
      registered += images[o.image].registered ? 1 : 0;
      kept.push_back(o);
    }
    p.observations = std::move(kept);
    if (registered < 2) p.triangulated = false;
  }
  return removed;
}

double ImageBlock::reprojectionRmse() const {
  double sum = 0.0;
  long n = 0;
  for (const auto& p : points) {
    if (!p.triangulated) continue;
    for (const auto& o : p.observations) {
      if (!images[o.image].registered) continue;
      const double e = reprojectionError(o, p.position);
      if (!std::isfinite(e)) continue;
      sum += e * e;
      ++n;
    }
  }
  return n > 0 ? std::sqrt(sum / n) : 0.0;
}

int ImageBlock::registeredCount(int date) const {
  int n = 0;
  for (const auto& im : images) n += im.registered && (date < 0 || im.date == date) ? 1 : 0;
  return n;
}

}  // namespace volchange::registration
