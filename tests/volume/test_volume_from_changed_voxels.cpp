// VolumeFromChangedVoxels on generated surfaces with analytic volumes, fed with the voxels a perfect
// detector would report (the detector is not involved).

#include "synthetic_site.h"

#include <volchange/common/error.h>
#include <volchange/filters/changed_point_voxels.h>
#include <volchange/filters/volume_from_changed_voxels.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace volchange {
namespace {

using test::SiteSampler;
using Volume = VolumeFromChangedVoxels;

constexpr double kSpacing = 0.15;  // the demolition scene's default sample spacing
constexpr double kNoise = 0.02;
constexpr double kLeaf = 0.1;

using Pair = test::SitePair;

bool inside(double x, double y, const Eigen::Vector2d& min, const Eigen::Vector2d& max) {
  return x >= min.x() && x <= max.x() && y >= min.y() && y <= max.y();
}

/// A box on flat ground in the reference, gone in the target (whose ground under it is new).
Pair removedBox(const Eigen::Vector2d& min, const Eigen::Vector2d& max, double height, std::uint32_t seed,
                const std::function<bool(double, double)>& target_keep = {}) {
  Pair p;
  SiteSampler s(kSpacing, kNoise, seed);
  const Eigen::Vector2d site_min(0, 0), site_max(30, 30);
  s.horizontal(p.reference, site_min, site_max, 0.0, false, [&](double x, double y) { return !inside(x, y, min, max); });
  s.box(p.reference, min, max, 0.0, height, true);
  s.horizontal(p.target, site_min, site_max, 0.0, false, [&](double x, double y) {
    return !inside(x, y, min, max) && (!target_keep || target_keep(x, y));
  });
  s.horizontal(p.target, min, max, 0.0, true, target_keep);
  p.voxels = voxelsOfChangedPoints(p.reference, s.changedOf(p.reference), p.target, s.changedOf(p.target), kLeaf);
  return p;
}

Volume::Summary run(const Pair& p, double grid_size = 0.0, int threads = 0) {
  Volume::Options o;
  o.grid_size = grid_size;
  o.threads = threads;
  return test::measureVolume(p, o);
}

/// The voxels of the points \p s sampled as changed, then the removed volume within 2% of \p truth and
/// almost nothing added.
void expectRemovedFromTheLabels(Pair& p, SiteSampler& s, double truth) {
  p.voxels = voxelsOfChangedPoints(p.reference, s.changedOf(p.reference), p.target, s.changedOf(p.target), kLeaf);
  const Volume::Summary v = run(p);
  std::cout << v.FullReport();
  EXPECT_NEAR(v.removed_m3, truth, 0.02 * truth);
  EXPECT_LT(v.added_m3, 0.01 * truth);
}

TEST(VolumeFromChangedVoxels, RemovedBoxWithinAFractionOfTheEdgeCellsQuantisation) {
  const Eigen::Vector2d min(7.13, 9.37), max(17.13, 17.37);  // 10 x 8 m, off the lattice
  const double height = 6.0, truth = 10.0 * 8.0 * height;
  const Volume::Summary s = run(removedBox(min, max, height, 11));
  std::cout << s.FullReport();
  // Counting every edge cell full or empty would be off by up to perimeter * s * height / 2.
  const double quantisation = 2.0 * (10.0 + 8.0) * s.grid_size * height / 2.0;
  EXPECT_NEAR(s.removed_m3, truth, 0.1 * quantisation) << "quantisation bound " << quantisation;
  EXPECT_NEAR(s.removed_m3, truth, 0.01 * truth);
  EXPECT_LT(s.added_m3, 0.005 * truth);
  EXPECT_TRUE(s.grid_size_automatic);
  EXPECT_GE(s.grid_size, kLeaf);
  EXPECT_NEAR(std::fmod(s.grid_size / kLeaf + 1e-9, 1.0), 0.0, 1e-6) << "a multiple of the leaf size";
}

TEST(VolumeFromChangedVoxels, FootprintEdgeCellsSumToTheirCoveredArea) {
  // A fixed grid of 0.5 m and boxes shifted by sub-cell amounts: the cells the footprint's edge crosses
  // must add up to covered area * height, not to their full area.
  const double height = 5.0, s = 0.5;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> offset(0.0, s);
  double edge_measured = 0.0, edge_truth = 0.0, total_error = 0.0, total_truth = 0.0;
  for (int trial = 0; trial < 4; ++trial) {
    const Eigen::Vector2d min(6.0 + offset(rng), 7.0 + offset(rng)), max(min + Eigen::Vector2d(9.0, 7.0));
    const Pair p = removedBox(min, max, height, 100 + trial);
    const Volume::Summary r = run(p, s);
    for (const auto& c : r.cells) {
      const double x0 = r.origin.x() + c.ix * s, y0 = r.origin.y() + c.iy * s;
      const double fx = std::clamp(std::min(x0 + s, max.x()) - std::max(x0, min.x()), 0.0, s) / s;
      const double fy = std::clamp(std::min(y0 + s, max.y()) - std::max(y0, min.y()), 0.0, s) / s;
      const double covered = fx * fy;
      if (covered > 0.0 && covered < 1.0) {
        edge_measured += -c.height_change * s * s;
        edge_truth += covered * height * s * s;
      }
    }
    total_error += r.removed_m3 - 9.0 * 7.0 * height;
    total_truth += 9.0 * 7.0 * height;
  }
  std::cout << "edge cells: measured " << edge_measured << " m3, covered area x height " << edge_truth
            << " m3; total error " << total_error << " of " << total_truth << " m3\n";
  EXPECT_NEAR(edge_measured, edge_truth, 0.05 * edge_truth);
  EXPECT_NEAR(total_error, 0.0, 0.01 * total_truth);
}

TEST(VolumeFromChangedVoxels, SmallObjectsIntervalsHoldTheirVolumeAtEveryPhase) {
  // Car-sized boxes (4.5 x 1.8 x 1.5 m) at sub-cell placements: most of their volume is in cells their
  // edges cross, and where an edge falls between the last points either side is one error for the
  // whole footprint, not one per cell.
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> offset(0.0, 1.0);
  int inside = 0, trials = 8;
  for (int trial = 0; trial < trials; ++trial) {
    const Eigen::Vector2d min(9.0 + offset(rng), 11.0 + offset(rng)), max(min + Eigen::Vector2d(1.8, 4.5));
    const double truth = 1.8 * 4.5 * 1.5;
    const Volume::Summary v = run(removedBox(min, max, 1.5, 300 + trial));
    const VolumeInterval& r = v.removed_interval;
    std::cout << "removed " << r.volume_m3 << " in [" << r.lo95() << ", " << r.hi95() << "] (edges " << r.edge_sigma_m3
              << ", cells " << r.random_sigma_m3 << "), truth " << truth << "\n";
    EXPECT_GT(r.edge_sigma_m3, 0.5 * r.random_sigma_m3) << "edge cells hold much of a small object's error";
    inside += r.contains(truth);
    EXPECT_LT(r.hi95() - r.lo95(), 0.25 * truth) << "not so wide as to say nothing";
  }
  EXPECT_GE(inside, trials - 1);
}

TEST(VolumeFromChangedVoxels, ConeHeapAddedVolumeNearAnalytic) {
  Pair p;
  SiteSampler s(kSpacing, kNoise, 21);
  const Eigen::Vector2d c(15.3, 14.8);
  const double r = 5.0, h = 3.0, truth = M_PI * r * r * h / 3.0;
  auto under = [&](double x, double y) { return std::hypot(x - c.x(), y - c.y()) <= r; };
  s.horizontal(p.reference, {0, 0}, {30, 30}, 0.0, false, [&](double x, double y) { return !under(x, y); });
  s.horizontal(p.reference, {0, 0}, {30, 30}, 0.0, true, under);  // the ground the heap buries
  s.horizontal(p.target, {0, 0}, {30, 30}, 0.0, false, [&](double x, double y) { return !under(x, y); });
  s.cone(p.target, c, r, h, 0.0, true);
  p.voxels = voxelsOfChangedPoints(p.reference, s.changedOf(p.reference), p.target, s.changedOf(p.target), kLeaf);
  const Volume::Summary v = run(p);
  std::cout << v.FullReport() << "cone truth " << truth << " m3\n";
  EXPECT_NEAR(v.added_m3, truth, 0.03 * truth);
  EXPECT_LT(v.removed_m3, 0.01 * truth);
}

TEST(VolumeFromChangedVoxels, HoleInOneDateCreatesNoVolume) {
  // Nothing changed; the target misses a 3 x 3 m patch of ground (an occlusion) and the detector flags
  // it (the reference has points there, the target none). It must not count as a drop to zero.
  Pair p;
  SiteSampler s(kSpacing, kNoise, 31);
  const Eigen::Vector2d hole_min(10.2, 11.1), hole_max(13.2, 14.1);
  auto in_hole = [&](double x, double y) { return inside(x, y, hole_min, hole_max); };
  s.horizontal(p.reference, {0, 0}, {30, 30}, 2.0, false, [&](double x, double y) { return !in_hole(x, y); });
  s.horizontal(p.reference, {0, 0}, {30, 30}, 2.0, true, in_hole);
  s.horizontal(p.target, {0, 0}, {30, 30}, 2.0, false, [&](double x, double y) { return !in_hole(x, y); });
  p.voxels = voxelsOfChangedPoints(p.reference, s.changedOf(p.reference), p.target, s.changedOf(p.target), kLeaf);
  ASSERT_FALSE(p.voxels.empty());
  const Volume::Summary v = run(p);
  std::cout << v.FullReport();
  EXPECT_LT(v.removed_m3, 0.05 * 9.0) << "a 5 cm mean drop over the hole at most";
  EXPECT_LT(v.added_m3, 0.05 * 9.0);
  EXPECT_GT(v.cells_filled + v.cells_left_out, 0);
}

TEST(VolumeFromChangedVoxels, HoleUnderRemovedBoxIsFilledFromNeighbours) {
  const Eigen::Vector2d min(7.13, 9.37), max(17.13, 17.37);
  auto keep = [](double x, double y) { return !(x > 11.0 && x < 12.2 && y > 12.0 && y < 13.1); };
  const Volume::Summary s = run(removedBox(min, max, 6.0, 12, keep));
  EXPECT_GT(s.cells_filled, 0);
  EXPECT_NEAR(s.removed_m3, 480.0, 0.01 * 480.0);
}

TEST(VolumeFromChangedVoxels, RemovedBlockUnderAnUnchangedOverhang) {
  // A roof slab at 8 m stays; a 4 x 4 x 4 m block under it goes. The top surface never changes: only the
  // column inside the changed extent may count.
  Pair p;
  SiteSampler s(kSpacing, kNoise, 41);
  const Eigen::Vector2d bmin(12.1, 12.3), bmax(16.1, 16.3);
  for (PointCloud* c : {&p.reference, &p.target}) {
    s.horizontal(*c, {0, 0}, {30, 30}, 0.0, false, [&](double x, double y) { return !inside(x, y, bmin, bmax); });
    s.horizontal(*c, {9, 9}, {20, 20}, 8.0, false);
  }
  s.box(p.reference, bmin, bmax, 0.0, 4.0, true);
  s.horizontal(p.target, bmin, bmax, 0.0, true);
  expectRemovedFromTheLabels(p, s, 64.0);
}

TEST(VolumeFromChangedVoxels, AStoreyRemovedBesideAHoleAtTheFacadesFootCountsItsFootprintOnly) {
  // The top storey (3 m) of a 10 x 10 m building goes. The reference has a hole in the ground along the
  // east facade's foot; the target's ground there is flagged changed, as a detector does beside a hole
  // (the changed space then reaches the ground). The cells across that facade must not give the
  // reference's roof to the ground outside, nor the target's ground to the slab inside.
  Pair p;
  SiteSampler s(kSpacing, kNoise, 43);
  const Eigen::Vector2d bmin(10.17, 10.29), bmax(20.17, 20.29);
  const auto outside = [&](double x, double y) { return !inside(x, y, bmin, bmax); };
  const auto besideEastFoot = [&](double x, double y) { return x > bmax.x() && x < bmax.x() + 1.5 && y > bmin.y() && y < bmax.y(); };
  s.horizontal(p.reference, {0, 0}, {30, 30}, 0.0, false, [&](double x, double y) { return outside(x, y) && !besideEastFoot(x, y); });
  s.horizontal(p.target, {0, 0}, {30, 30}, 0.0, false, [&](double x, double y) { return outside(x, y) && !besideEastFoot(x, y); });
  s.horizontal(p.target, {bmax.x(), bmin.y()}, {bmax.x() + 1.5, bmax.y()}, 0.0, true);
  const Eigen::Vector2d corners[4] = {bmin, {bmax.x(), bmin.y()}, bmax, {bmin.x(), bmax.y()}};
  for (int k = 0; k < 4; ++k) {
    for (PointCloud* c : {&p.reference, &p.target}) s.wall(*c, corners[k], corners[(k + 1) % 4], 0.0, 3.0, false);
    s.wall(p.reference, corners[k], corners[(k + 1) % 4], 3.0, 6.0, true);
  }
  s.horizontal(p.reference, bmin, bmax, 6.0, true);
  s.horizontal(p.target, bmin, bmax, 3.0, true);
  expectRemovedFromTheLabels(p, s, 300.0);
}

TEST(VolumeFromChangedVoxels, OutliersDoNotRaiseTheSurface) {
  Pair p = removedBox({7.13, 9.37}, {17.13, 17.37}, 6.0, 13);
  SiteSampler s(kSpacing, kNoise, 14);
  s.outliers(p.reference, {7, 9, 6.5}, {17, 17, 12}, 60);
  s.outliers(p.target, {7, 9, 0.5}, {17, 17, 5.5}, 60);
  const Volume::Summary v = run(p);
  EXPECT_GT(v.outliers_rejected, 60u);
  EXPECT_NEAR(v.removed_m3, 480.0, 0.01 * 480.0);
}

TEST(VolumeFromChangedVoxels, DeterministicWhateverTheVoxelOrder) {
  Pair p = removedBox({7.13, 9.37}, {17.13, 17.37}, 6.0, 15);
  const Volume::Summary a = run(p);
  std::shuffle(p.voxels.begin(), p.voxels.end(), std::mt19937(3));
  const Volume::Summary b = run(p);
  EXPECT_EQ(a.removed_m3, b.removed_m3);
  EXPECT_EQ(a.added_m3, b.added_m3);
  ASSERT_EQ(a.cells.size(), b.cells.size());
  for (std::size_t i = 0; i < a.cells.size(); ++i) EXPECT_EQ(a.cells[i].height_change, b.cells[i].height_change);
}

TEST(VolumeFromChangedVoxels, SameCellsWhateverTheThreadCount) {
  Pair p = removedBox({7.13, 9.37}, {17.13, 17.37}, 6.0, 18);
  SiteSampler s(kSpacing, kNoise, 19);
  s.outliers(p.reference, {7, 9, 6.5}, {17, 17, 12}, 40);  // isolated points: the neighbour search's far path
  const Volume::Summary one = run(p, 0.0, 1);
  for (int threads : {2, 3, 7}) {
    const Volume::Summary many = run(p, 0.0, threads);
    EXPECT_EQ(one.removed_m3, many.removed_m3) << threads;
    EXPECT_EQ(one.added_m3, many.added_m3) << threads;
    EXPECT_EQ(one.outliers_rejected, many.outliers_rejected) << threads;
    ASSERT_EQ(one.cells.size(), many.cells.size()) << threads;
    for (std::size_t i = 0; i < one.cells.size(); ++i) {
      EXPECT_EQ(one.cells[i].reference_height, many.cells[i].reference_height) << threads;
      EXPECT_EQ(one.cells[i].target_height, many.cells[i].target_height) << threads;
    }
  }
}

TEST(VolumeFromChangedVoxels, RefusesBadOptionsAndMismatchedShifts) {
  Volume::Options o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.grid_size = -1.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("grid_size"), std::string::npos);
  Pair p = removedBox({7.13, 9.37}, {9.13, 11.37}, 2.0, 16);
  p.target.shift = Eigen::Vector3d(1.0, 0.0, 0.0);
  Volume volume;
  volume.setReferenceCloud(p.reference);
  volume.setTargetCloud(p.target);
  volume.setChangedVoxels(p.voxels);
  EXPECT_THROW(volume.compute(), Error);
  Volume unset;
  EXPECT_THROW(unset.compute(), Error);
}

TEST(VolumeFromChangedVoxels, NoChangedVoxelsNoVolume) {
  Pair p = removedBox({7.13, 9.37}, {9.13, 11.37}, 2.0, 17);
  p.voxels.clear();
  const Volume::Summary v = run(p);
  EXPECT_EQ(v.removed_m3, 0.0);
  EXPECT_EQ(v.added_m3, 0.0);
  EXPECT_TRUE(v.cells.empty());
}

}  // namespace
}  // namespace volchange
