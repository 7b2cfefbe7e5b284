#pragma once
// Small generated sites with known change, for the detector's tests: surfaces sampled at random with a
// given spacing and Gaussian noise along their normals, each point labelled with what it belongs to.

#include <volchange/common/point_cloud.h>
#include <volchange/filters/hierarchical_octree_comparator.h>

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <random>
#include <vector>

namespace volchange::test {

/// A cloud and one label per point (0 = stable; other values name the object, e.g. 1 = changed).
struct LabelledCloud {
  PointCloud cloud;
  std::vector<std::uint8_t> label;
  void append(const Eigen::Vector3d& p, std::uint8_t l) {
    cloud.points.emplace_back(p.cast<float>());
    label.push_back(l);
  }
};

/// The sites' sampling: a UAV dense cloud's spacing and a good one's noise.
constexpr double kSiteSpacing = 0.15;
constexpr double kSiteNoise = 0.015;

/// Points to skip (holes), in the cloud's local frame.
using Mask = std::function<bool(const Eigen::Vector3d&)>;

class SurfaceSampler {
 public:
  SurfaceSampler(std::uint32_t seed, double spacing, double noise) : rng_(seed), spacing_(spacing), noise_(noise) {}

  /// The rectangle corner + a*u + b*v, a, b in [0, 1]; label \p l; points where \p skip holds are left out.
  void rectangle(LabelledCloud& out, const Eigen::Vector3d& corner, const Eigen::Vector3d& u, const Eigen::Vector3d& v,
                 std::uint8_t l, const Mask& skip = {});
  /// The four upright faces of an axis-aligned box (its walls: no roof, no bottom).
  void sides(LabelledCloud& out, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, std::uint8_t l, const Mask& skip = {});
  /// The faces of an axis-aligned box except its bottom.
  void box(LabelledCloud& out, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, std::uint8_t l, const Mask& skip = {});
  /// \p n points scattered uniformly in a ball (a speck, a tree crown).
  void ball(LabelledCloud& out, const Eigen::Vector3d& center, double radius, int n, std::uint8_t l);

 private:
  std::mt19937 rng_;
  double spacing_;
  double noise_;
};

/// A 40 x 40 m site, label 0: ground at z = 0 and a 10 x 10 x 8 m building at x, y in [5, 15]; \p skip: holes.
void addSite(SurfaceSampler& sampler, LabelledCloud& out, const Mask& skip = {});

/// Whether \p p lies over the footprint of the box [lo, hi] grown by \p margin in x and y.
inline bool overFootprint(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                          double margin = 0.0) {
  return p.x() > lo.x() - margin && p.x() < hi.x() + margin && p.y() > lo.y() - margin && p.y() < hi.y() + margin;
}

/// Fraction of points with flag set among those whose label satisfies \p which.
double flaggedFraction(const std::vector<std::uint8_t>& flags, const std::vector<std::uint8_t>& label,
                       const std::function<bool(std::uint8_t)>& which);

/// The share of both dates' points labelled \p which that \p comparator flagged (run on \p reference and
/// \p target).
double flaggedInBoth(const HierarchicalOctreeComparator& comparator, const LabelledCloud& reference,
                     const LabelledCloud& target, std::uint8_t which);

/// Bounds on the share of one label's points flagged (flaggedInBoth).
struct FlaggedShare {
  std::uint8_t label;
  const char* name;
  double at_least, at_most;
};
/// Prints each label's flagged share and expects it within its bounds.
void expectFlaggedShares(const HierarchicalOctreeComparator& comparator, const LabelledCloud& reference,
                         const LabelledCloud& target, std::initializer_list<FlaggedShare> bounds);

/// Runs \p comparator on the pair with \p options and prints its full report (shown on failure).
HierarchicalOctreeComparator::Summary compare(HierarchicalOctreeComparator& comparator, const PointCloud& reference,
                                              const PointCloud& target,
                                              const HierarchicalOctreeComparator::Options& options = {});

}  // namespace volchange::test
