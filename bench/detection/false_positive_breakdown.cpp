// false_positive_breakdown: where the detector's false positives come from on a family of family_scene.h
// (its change pair and its no-change control), for a chosen seed. Each false positive is described by
// what the data says around it: how many points of its own date lie within 2 and 4 of that date's
// spacings (an isolated point has none), how far the nearest point of the other date is (in spacings),
// and which stage would have dropped it (the outlier rule, the component filter), by point class; for the
// flagged outliers, which point rule keeps them (the rules whose switching off alone clears them) and how
// far their own date's nearest surface point is, in noise deviations; and where they stand: isolated or
// in a cluster, on their own date's surface (within the plane distance of its plane there: no point rule
// can part them from that surface's noise), off it by a real change (within two surface distances of the
// truth's changed surface points), or elsewhere.
// --list writes each false positive's place to stderr.

#include <volchange/filters/hierarchical_octree_comparator.h>
#include <volchange/scene/family_scene.h>

#include "command_line.h"

#include <Eigen/Eigenvalues>
#include <boost/program_options.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <unordered_map>
#include <vector>

using namespace volchange;

namespace {

/// Points of one date in a hash of cubes, for radius counts.
class Grid {
 public:
  Grid(const std::vector<Eigen::Vector3f>& points, float cell) : points_(points), cell_(cell) {
    for (std::size_t i = 0; i < points.size(); ++i) cells_[key(points[i])].push_back(static_cast<std::uint32_t>(i));
  }
  /// Points within \p radius of \p p (p itself, when it is one of them, counted).
  std::size_t count(const Eigen::Vector3f& p, float radius) const {
    std::size_t n = 0;
    visit(p, radius, [&](std::uint32_t i) { n += (points_[i] - p).norm() <= radius; });
    return n;
  }
  /// The points within \p radius of \p p.
  std::vector<Eigen::Vector3f> within(const Eigen::Vector3f& p, float radius) const {
    std::vector<Eigen::Vector3f> out;
    visit(p, radius, [&](std::uint32_t i) {
      if ((points_[i] - p).norm() <= radius) out.push_back(points_[i]);
    });
    return out;
  }
  float nearest(const Eigen::Vector3f& p, float radius, bool skip_self) const {
    float best = radius * 2;
    visit(p, radius, [&](std::uint32_t i) {
      const float d = (points_[i] - p).norm();
      if (!(skip_self && d == 0.0f)) best = std::min(best, d);
    });
    return best;
  }

 private:
  using Key = std::int64_t;
  Key pack(std::int64_t x, std::int64_t y, std::int64_t z) const { return (x & 0x1fffff) | ((y & 0x1fffff) << 21) | ((z & 0x1fffff) << 42); }
  Key key(const Eigen::Vector3f& p) const {
    return pack(std::int64_t(std::floor(p.x() / cell_)), std::int64_t(std::floor(p.y() / cell_)), std::int64_t(std::floor(p.z() / cell_)));
  }
  template <class F>
  void visit(const Eigen::Vector3f& p, float radius, F f) const {
    const int reach = static_cast<int>(std::ceil(radius / cell_));
    const std::int64_t cx = std::int64_t(std::floor(p.x() / cell_)), cy = std::int64_t(std::floor(p.y() / cell_)),
                       cz = std::int64_t(std::floor(p.z() / cell_));
    for (int dx = -reach; dx <= reach; ++dx)
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dz = -reach; dz <= reach; ++dz) {
          const auto it = cells_.find(pack(cx + dx, cy + dy, cz + dz));
          if (it != cells_.end())
            for (auto i : it->second) f(i);
        }
  }
  const std::vector<Eigen::Vector3f>& points_;
  float cell_;
  std::unordered_map<Key, std::vector<std::uint32_t>> cells_;
};

/// The distance of \p p to the least-squares plane of \p v (at least 3 points).
float planeDistance(const std::vector<Eigen::Vector3f>& v, const Eigen::Vector3f& p) {
  Eigen::Vector3f m = Eigen::Vector3f::Zero();
  for (const Eigen::Vector3f& q : v) m += q;
  m /= static_cast<float>(v.size());
  Eigen::Matrix3f cov = Eigen::Matrix3f::Zero();
  for (const Eigen::Vector3f& q : v) cov += (q - m) * (q - m).transpose();
  const Eigen::Vector3f n = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f>(cov).eigenvectors().col(0);
  return std::abs(n.dot(p - m));
}

float medianSpacing(const Grid& grid, const std::vector<Eigen::Vector3f>& points, float guess) {
  std::vector<float> d;
  for (std::size_t i = 0; i < points.size(); i += std::max<std::size_t>(1, points.size() / 2000))
    d.push_back(grid.nearest(points[i], 4 * guess, true));
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

struct Run {
  std::vector<std::uint8_t> flags[2];
  double surface_distance = 0.0, plane_distance = 0.0;  ///< the detector's, m
};

Run detect(const scene::Series& pair, HierarchicalOctreeComparator::Options options) {
  HierarchicalOctreeComparator comparator;
  comparator.setOptions(options);
  comparator.setReferenceCloud(pair.dates[0].cloud);
  comparator.setTargetCloud(pair.dates[1].cloud);
  const auto summary = comparator.compute();
  return {{comparator.referenceChanged(), comparator.targetChanged()}, summary.surface_distance, summary.plane_distance};
}

void describe(const char* what, const scene::Series& pair, const HierarchicalOctreeComparator::Options& options, bool list) {
  const Run base = detect(pair, options);
  auto no_components = options;
  no_components.min_component = 1;
  no_components.min_component_extent = 0.0;
  auto no_outlier_rule = options;
  no_outlier_rule.disabled_rules |= static_cast<unsigned>(HierarchicalOctreeComparator::PointRule::Outliers);
  const Run loose = detect(pair, no_components), unruled = detect(pair, no_outlier_rule);
  // Which rule keeps each flagged free outlier: the rules whose switching off clears its flag.
  using PR = HierarchicalOctreeComparator::PointRule;
  const PR keepers[] = {PR::PlaneOffset, PR::ColumnEvidence, PR::WallHiding, PR::FacingDisplacement, PR::UnderCover};
  std::vector<Run> without;
  for (const PR rule : keepers) {
    auto o = options;
    o.disabled_rules |= static_cast<unsigned>(rule);
    without.push_back(detect(pair, o));
  }
  std::map<unsigned, std::size_t> kept_by;  // those rule bits -> flagged free outliers
  // Each flagged free outlier by where it stands (see the file comment): [clustered][place].
  enum Place { kOnChanged, kOnUnchanged, kByChange, kElsewhere, kPlaces };
  std::size_t placed[2][kPlaces] = {};
  // Each flagged free outlier's distance to its own date's nearest surface point (not an outlier), in
  // noise deviations: <2, 2-4, 4-8, 8-16, 16+.
  std::size_t off_surface[5] = {};
  const auto& truth = pair.intervals[0];
  const std::vector<std::uint8_t>* t[2] = {&truth.reference_changed, &truth.target_changed};
  std::vector<Eigen::Vector3f> local[2];
  for (int d = 0; d < 2; ++d) {
    const auto& c = pair.dates[std::size_t(d)].cloud;
    for (std::size_t i = 0; i < c.size(); ++i) local[d].push_back((c.global(i) - pair.dates[0].cloud.shift).cast<float>());
  }
  const float guess = static_cast<float>(pair.options.point_spacing);
  const Grid grids[2] = {Grid(local[0], 2 * guess), Grid(local[1], 2 * guess)};
  std::vector<Eigen::Vector3f> surface_only[2];
  for (int d = 0; d < 2; ++d)
    for (std::size_t i = 0; i < local[d].size(); ++i)
      if (pair.dates[std::size_t(d)].point_class[i] != static_cast<std::uint8_t>(scene::PointClass::Outlier))
        surface_only[d].push_back(local[d][i]);
  const Grid surfaces[2] = {Grid(surface_only[0], 2 * guess), Grid(surface_only[1], 2 * guess)};
  std::vector<Eigen::Vector3f> outliers_only[2], changed_surface;
  for (int d = 0; d < 2; ++d)
    for (std::size_t i = 0; i < local[d].size(); ++i) {
      const bool outlier = pair.dates[std::size_t(d)].point_class[i] == static_cast<std::uint8_t>(scene::PointClass::Outlier);
      if (outlier) outliers_only[d].push_back(local[d][i]);
      else if ((*t[d])[i]) changed_surface.push_back(local[d][i]);
    }
  const Grid outlier_grids[2] = {Grid(outliers_only[0], 2 * guess), Grid(outliers_only[1], 2 * guess)};
  const Grid changed_grid(changed_surface, 2 * guess);
  const auto reach = static_cast<float>(base.surface_distance), plane_distance = static_cast<float>(base.plane_distance);
  const float sigma = static_cast<float>(pair.options.noise_sigma);
  const float spacing[2] = {medianSpacing(grids[0], local[0], guess), medianSpacing(grids[1], local[1], guess)};
  std::printf("%s: spacing %.3f / %.3f m (reference / target)\n", what, spacing[0], spacing[1]);
  // Per class: false positives; by own-date points within 2 and 4 spacings (the point itself excluded);
  // by the other date's nearest point; how many the component filter or the outlier rule drop.
  constexpr int kClasses = 8;
  struct Row {
    std::size_t fp = 0, own2[4] = {}, own4[4] = {}, other[4] = {}, loose_fp = 0, unruled_fp = 0;
  } rows[kClasses];
  const auto bucket = [](std::size_t n) { return n == 0 ? 0 : n <= 2 ? 1 : n <= 5 ? 2 : 3; };
  for (int d = 0; d < 2; ++d) {
    const auto& cls = pair.dates[std::size_t(d)].point_class;
    for (std::size_t i = 0; i < cls.size(); ++i) {
      if ((*t[d])[i]) continue;
      Row& r = rows[std::min<int>(cls[i], kClasses - 1)];
      r.loose_fp += loose.flags[d][i];
      r.unruled_fp += unruled.flags[d][i];
      if (!base.flags[d][i]) continue;
      ++r.fp;
      const Eigen::Vector3f& p = local[d][i];
      if (list) std::fprintf(stderr, "%s %d %d %.3f %.3f %.3f\n", what, d, int(cls[i]), p.x(), p.y(), p.z());
      if (cls[i] == static_cast<std::uint8_t>(scene::PointClass::Outlier)) {
        unsigned bits = 0;
        for (std::size_t k = 0; k < without.size(); ++k)
          if (!without[k].flags[d][i]) bits |= static_cast<unsigned>(keepers[k]);
        ++kept_by[bits];
        // Clustered: another outlier of its date within kClusterReach (the generator's clusters scatter
        // by 0.12 m about their centre); on its own surface: within the plane distance of the plane of
        // its date's surface points (not outliers) within r; by a change: the truth's changed surface
        // points of either date within 2 r.
        constexpr float kClusterReach = 0.5f;
        const bool clustered = outlier_grids[d].count(p, kClusterReach) >= 3;
        const std::vector<Eigen::Vector3f> own = surfaces[d].within(p, reach);
        Place place = kElsewhere;
        if (own.size() >= 5 && planeDistance(own, p) <= plane_distance) {
          const float to_changed = changed_grid.nearest(p, reach, false);
          place = to_changed < reach && std::abs(to_changed - surfaces[d].nearest(p, reach, false)) < 1e-6f ? kOnChanged : kOnUnchanged;
        } else if (changed_grid.count(p, 2 * reach) > 0) {
          place = kByChange;
        }
        ++placed[clustered][place];
        const float gap = surfaces[d].nearest(p, 16 * sigma, false) / sigma;
        ++off_surface[gap < 2 ? 0 : gap < 4 ? 1 : gap < 8 ? 2 : gap < 16 ? 3 : 4];
      }
      ++r.own2[bucket(grids[d].count(p, 2 * spacing[d]) - 1)];
      ++r.own4[bucket(grids[d].count(p, 4 * spacing[d]) - 1)];
      const float o = grids[1 - d].nearest(p, 8 * spacing[d], false) / spacing[d];
      ++r.other[o < 1 ? 0 : o < 2 ? 1 : o < 4 ? 2 : 3];
    }
  }
  std::printf("  class       false+  own<=2s: 0 / 1-2 / 3-5 / 6+   own<=4s: 0 / 1-2 / 3-5 / 6+   other: <1s / 1-2s / 2-4s / 4s+   "
              "no components  no outlier rule\n");
  for (int c = 0; c < kClasses; ++c) {
    const Row& r = rows[c];
    if (r.fp + r.loose_fp + r.unruled_fp == 0) continue;
    std::printf("  %-10s %7zu   %5zu %5zu %5zu %5zu   %5zu %5zu %5zu %5zu   %5zu %5zu %5zu %5zu   %13zu %16zu\n",
                scene::pointClassName(static_cast<scene::PointClass>(c)), r.fp, r.own2[0], r.own2[1], r.own2[2], r.own2[3],
                r.own4[0], r.own4[1], r.own4[2], r.own4[3], r.other[0], r.other[1], r.other[2], r.other[3], r.loose_fp, r.unruled_fp);
  }
  std::printf("  flagged free outliers by the PointRule bits whose switching off alone clears them (0: none):");
  for (const auto& [bits, n] : kept_by) std::printf(" %u:%zu", bits, n);
  std::printf("\n  flagged free outliers by their own date's nearest surface point (not an outlier), noise deviations"
              " <2 / 2-4 / 4-8 / 8-16 / 16+: %zu %zu %zu %zu %zu\n", off_surface[0], off_surface[1], off_surface[2], off_surface[3],
              off_surface[4]);
  std::printf("  flagged free outliers, isolated / clustered (another outlier within 0.5 m): on their own date's changed surface"
              " (within the plane distance of the plane of its surface points within r, the nearest of them changed) %zu / %zu,"
              " on an unchanged one %zu / %zu, off their surface within 2 r of a changed surface point %zu / %zu, elsewhere %zu / %zu\n",
              placed[0][kOnChanged], placed[1][kOnChanged], placed[0][kOnUnchanged], placed[1][kOnUnchanged], placed[0][kByChange],
              placed[1][kByChange], placed[0][kElsewhere], placed[1][kElsewhere]);
}

}  // namespace

int main(int argc, char** argv) {
  namespace po = boost::program_options;
  po::options_description desc("false_positive_breakdown options");
  desc.add_options()("help,h", "this help")("family", po::value<std::string>()->default_value("yard"), "scene family")(
      "seed", po::value<std::uint32_t>()->default_value(1), "scene seed")("threads", po::value<int>()->default_value(0),
                                                                          "detector threads")(
      "list", "also each false positive on stderr: pair, date (0 reference), class, x y z in the reference's local frame");
  po::variables_map vm;
  if (!bench::parseCommandLine(argc, argv, desc, vm)) return 0;
  scene::FamilyOptions fo;
  fo.seed = vm["seed"].as<std::uint32_t>();
  const scene::Family family = scene::familyFromName(vm["family"].as<std::string>());
  HierarchicalOctreeComparator::Options options;
  options.threads = vm["threads"].as<int>();
  describe("change pair", scene::generateFamilyPair(family, fo), options, vm.count("list") != 0);
  fo.no_change = true;
  describe("no-change control", scene::generateFamilyPair(family, fo), options, vm.count("list") != 0);
  return 0;
}
