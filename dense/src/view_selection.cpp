#include "view_selection.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace volchange::dense {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Under this many tie points seen, an image's own points are not trusted for its depth range.
constexpr std::size_t kMinPointsForRange = 20;
constexpr double kMinAxisAngleDeg = 10.0;

double quantile(std::vector<double> v, double q) {
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

bool visibleDepth(const DenseView& v, const Eigen::Vector3d& X, double* depth) {
  const Eigen::Vector3d Xc = v.toCamera(X);
  if (Xc.z() <= 0.0) return false;
  if (!v.inside(v.projectCamera(Xc))) return false;
  *depth = Xc.z();
  return true;
}

// A source's weight for one point seen by both at triangulation angle theta: COLMAP's and Goesele's
// preference for angles of 5..45 degrees, falling off quadratically under 5 and slowly above 45, times
// the similarity of the two images' resolutions at the point.
double pointWeight(double theta_deg, double resolution_ratio) {
  double w = theta_deg < 5.0 ? (theta_deg / 5.0) * (theta_deg / 5.0) : 1.0;
  if (theta_deg > 45.0) w *= std::max(0.0, 1.0 - (theta_deg - 45.0) / 45.0);
  return w * std::min(resolution_ratio, 1.0 / resolution_ratio);
}

}  // namespace

std::vector<Eigen::Vector3d> axisConvergencePoints(const std::vector<DenseView>& views) {
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i = 0; i < views.size(); ++i) {
    const Eigen::Vector3d ai = views[i].R.row(2).transpose();  // optical axis in the world
    for (std::size_t j = i + 1; j < views.size(); ++j) {
      const Eigen::Vector3d aj = views[j].R.row(2).transpose();
      const Eigen::Vector3d w0 = views[i].centre - views[j].centre;
      const double b = ai.dot(aj), d = ai.dot(w0), e = aj.dot(w0);
      const double denom = 1.0 - b * b;
      // Nearly parallel axes (neighbours in a strip) meet far behind the scene, if at all: only axes at
      // kMinAxisAngleDeg or more say where the cameras look.
      if (denom < std::pow(std::sin(kMinAxisAngleDeg * kPi / 180.0), 2)) continue;
      const double si = (b * e - d) / denom, sj = (e - b * d) / denom;
      if (si <= 0.0 || sj <= 0.0) continue;
      const Eigen::Vector3d pi = views[i].centre + si * ai, pj = views[j].centre + sj * aj;
      // Axes that pass far from each other do not look at a common point.
      if ((pi - pj).norm() > 0.1 * std::min(si, sj)) continue;
      out.push_back(0.5 * (pi + pj));
    }
  }
  return out;
}

std::vector<ViewNeighbourhood> selectViews(const std::vector<DenseView>& views, const std::vector<Eigen::Vector3d>& points,
                                           const DensifyOptions& options) {
  const int n = static_cast<int>(views.size());
  std::vector<ViewNeighbourhood> out(views.size());
  std::vector<Eigen::Vector3d> focus;  // computed only if an image needs it
  bool focus_done = false;
  for (int i = 0; i < n; ++i) {
    const DenseView& ref = views[i];
    std::vector<Eigen::Vector3d> samples;
    std::vector<double> depths;
    for (const auto& X : points) {
      double z;
      if (visibleDepth(ref, X, &z)) {
        samples.push_back(X);
        depths.push_back(z);
      }
    }
    ViewNeighbourhood& nb = out[i];
    if (depths.size() >= kMinPointsForRange) {
      nb.depth_min = 0.8 * quantile(depths, 0.01);
      nb.depth_max = 1.25 * quantile(depths, 0.99);
    } else {
      if (!focus_done) {
        focus = axisConvergencePoints(views);
        focus_done = true;
      }
      std::vector<double> fd;
      for (const auto& X : focus) {
        const double z = ref.toCamera(X).z();
        if (z > 0.0) fd.push_back(z);
      }
      double mid;
      if (!fd.empty()) {
        // The focus points say where the cameras look, not how far the scene extends: a wide range.
        mid = quantile(fd, 0.5);
        nb.depth_min = 0.2 * std::min(mid, quantile(fd, 0.1));
        nb.depth_max = 3.0 * std::max(mid, quantile(fd, 0.9));
      } else {
        // Parallel axes (a nadir block): the depth at which the nearest camera's image would overlap
        // this one by about 60% (a survey's usual overlap), widened 4 times each way.
        double baseline = std::numeric_limits<double>::infinity();
        for (int j = 0; j < n; ++j)
          if (j != i) baseline = std::min(baseline, (views[j].centre - ref.centre).norm());
        if (!(baseline > 0.0 && std::isfinite(baseline))) {
          nb.skip_reason = "no tie point in view and no other camera apart from it: no depth range";
          continue;
        }
        mid = baseline * ref.f / (0.4 * std::max(ref.width, ref.height));
        nb.depth_min = 0.25 * mid;
        nb.depth_max = 4.0 * mid;
      }
      // Frusta overlap: the reference's view sampled on a grid at depths about and before the focus.
      samples.clear();
      const int g = 12;
      for (double depth : {0.5 * mid, 0.7 * mid, mid})
        for (int a = 0; a < g; ++a)
          for (int b = 0; b < g; ++b)
            samples.push_back(ref.backproject((a + 0.5) * ref.width / g - 0.5, (b + 0.5) * ref.height / g - 0.5, depth));
    }
    struct Candidate {
      int view;
      double score;
      double median_angle;
    };
    std::vector<Candidate> candidates;
    for (int j = 0; j < n; ++j) {
      if (j == i) continue;
      double score = 0.0;
      std::vector<double> angles;
      for (const auto& X : samples) {
        double zj;
        if (!visibleDepth(views[j], X, &zj)) continue;
        const Eigen::Vector3d ri = (ref.centre - X).normalized(), rj = (views[j].centre - X).normalized();
        const double theta = std::acos(std::clamp(ri.dot(rj), -1.0, 1.0)) * 180.0 / kPi;
        const double zi = ref.toCamera(X).z();
        score += pointWeight(theta, (zi / ref.f) / (zj / views[j].f));
        angles.push_back(theta);
      }
      if (angles.empty()) continue;
      const double median_angle = quantile(angles, 0.5);
      if (median_angle < options.min_triangulation_angle_deg || score <= 0.0) continue;
      candidates.push_back({j, score, median_angle});
    }
    std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
      return a.score != b.score ? a.score > b.score : a.view < b.view;
    });
    for (const auto& c : candidates) {
      if (static_cast<int>(nb.sources.size()) == options.num_source_views) break;
      nb.sources.push_back(c.view);
    }
    if (nb.sources.empty())
      nb.skip_reason = "no other image sees its part of the scene at a triangulation angle of " +
                       std::to_string(options.min_triangulation_angle_deg) + " degrees or more";
  }
  return out;
}

}  // namespace volchange::dense
