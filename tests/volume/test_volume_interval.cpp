// The volumes' 95% intervals (VolumeFromChangedVoxels's uncertainty model, VolumeInterval): on generated
// pairs with analytic volumes the truth lies inside; a pair with nothing changed gives intervals that hold
// 0; the intervals widen with the noise and the registration residual while the volumes stay.

#include "synthetic_site.h"

#include <volchange/filters/changed_point_voxels.h>
#include <volchange/filters/pair_change.h>
#include <volchange/filters/volume_from_changed_voxels.h>
#include <volchange/scene/demolition_scene.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

namespace volchange {
namespace {

using test::SiteSampler;
using Volume = VolumeFromChangedVoxels;

constexpr double kSpacing = 0.15;
constexpr double kLeaf = 0.1;

struct Pair : test::SitePair {
  double removed = 0.0, added = 0.0;  // analytic
};

bool inside(double x, double y, const Eigen::Vector2d& min, const Eigen::Vector2d& max) {
  return x >= min.x() && x <= max.x() && y >= min.y() && y <= max.y();
}

/// A box on flat ground removed and a cone heap added elsewhere, at random places off the lattice, the
/// target moved by \p offset (a misregistration); the voxels of the truly changed points.
Pair boxAndHeap(std::uint32_t seed, double noise, const Eigen::Vector3d& offset) {
  Pair p;
  SiteSampler s(kSpacing, noise, seed);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(0.0, 1.0);
  const Eigen::Vector2d bmin(4.0 + jitter(rng), 5.0 + jitter(rng)), bmax = bmin + Eigen::Vector2d(8.0, 6.0);
  const double height = 4.0 + jitter(rng);
  const Eigen::Vector2d c(22.0 + jitter(rng), 20.0 + jitter(rng));
  const double r = 4.0, h = 2.5;
  const auto under = [&](double x, double y) { return std::hypot(x - c.x(), y - c.y()) <= r; };
  const auto elsewhere = [&](double x, double y) { return !inside(x, y, bmin, bmax) && !under(x, y); };
  s.horizontal(p.reference, {0, 0}, {30, 30}, 0.0, false, elsewhere);
  s.box(p.reference, bmin, bmax, 0.0, height, true);
  s.horizontal(p.reference, {0, 0}, {30, 30}, 0.0, true, under);
  s.horizontal(p.target, {0, 0}, {30, 30}, 0.0, false, elsewhere);
  s.horizontal(p.target, bmin, bmax, 0.0, true);
  s.cone(p.target, c, r, h, 0.0, true);
  for (auto& q : p.target.points) q += offset.cast<float>();
  p.voxels = voxelsOfChangedPoints(p.reference, s.changedOf(p.reference), p.target, s.changedOf(p.target), kLeaf);
  p.removed = 8.0 * 6.0 * height;
  p.added = M_PI * r * r * h / 3.0;
  return p;
}

Volume::Summary run(const Pair& p, double registration_residual = 0.0) {
  Volume::Options o;
  o.registration_residual = registration_residual;
  return test::measureVolume(p, o);
}

void print(const char* what, double truth, const VolumeInterval& v) {
  std::printf("%s: truth %.3f, estimate %.3f, 95%% [%.3f, %.3f] (sigma cells %.3f, registration %.3f)\n", what, truth,
              v.volume_m3, v.lo95(), v.hi95(), v.random_sigma_m3, v.systematic_sigma_m3);
}

TEST(VolumeInterval, SeriesSumAddsTheSystematicPartsLinearly) {
  VolumeInterval a{100.0, 90.0, 3.0, 2.0}, b{50.0, 45.0, 4.0, 1.0};
  const VolumeInterval t = VolumeInterval::sum({a, b});
  EXPECT_DOUBLE_EQ(t.volume_m3, 150.0);
  EXPECT_DOUBLE_EQ(t.above_detection_m3, 135.0);
  EXPECT_DOUBLE_EQ(t.random_sigma_m3, 5.0);
  EXPECT_DOUBLE_EQ(t.systematic_sigma_m3, 3.0);
  EXPECT_NEAR(t.hi95(), 150.0 + VolumeInterval::kZ95 * std::sqrt(34.0), 1e-9);
  EXPECT_NEAR(t.lo95(), 135.0 - VolumeInterval::kZ95 * std::sqrt(34.0), 1e-9);
}

TEST(VolumeInterval, AnalyticVolumesInsideTheIntervalsOfGeneratedPairs) {
  // A 2 cm vertical misregistration (and 1 cm across), stated as the residual it is: 0.03 m RMS.
  const Eigen::Vector3d offset(0.01, -0.01, 0.02);
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    const Pair p = boxAndHeap(seed, 0.02, offset);
    const Volume::Summary s = run(p, offset.norm());
    print("removed", p.removed, s.removed_interval);
    print("added", p.added, s.added_interval);
    EXPECT_TRUE(s.removed_interval.contains(p.removed)) << "seed " << seed;
    EXPECT_TRUE(s.added_interval.contains(p.added)) << "seed " << seed;
    // Not absurdly wide: within 10% of the volume either side.
    EXPECT_LT(s.removed_interval.hi95() - s.removed_interval.lo95(), 0.2 * p.removed) << "seed " << seed;
    EXPECT_LT(s.added_interval.hi95() - s.added_interval.lo95(), 0.2 * p.added) << "seed " << seed;
    for (const auto& c : s.cells) ASSERT_GT(c.height_change_sigma, 0.0);
  }
}

/// The same flat ground surveyed twice (new sampling at \p noise, the target \p offset higher: a vertical
/// misregistration), 12 x 12 m of it flagged as changed, as a detector's false alarm would.
Pair flaggedFlatGround(double noise, double offset) {
  Pair p;
  SiteSampler s(kSpacing, noise, 7);
  s.horizontal(p.reference, {0, 0}, {30, 30}, 1.0, false);
  s.horizontal(p.target, {0, 0}, {30, 30}, 1.0 + offset, false);
  const auto flagged = [](const PointCloud& c) {
    std::vector<std::uint8_t> f(c.size());
    for (std::size_t i = 0; i < c.size(); ++i) f[i] = inside(c.points[i].x(), c.points[i].y(), {9, 9}, {21, 21});
    return f;
  };
  p.voxels = voxelsOfChangedPoints(p.reference, flagged(p.reference), p.target, flagged(p.target), kLeaf);
  return p;
}

TEST(VolumeInterval, NothingChangedOverAFlaggedAreaGivesIntervalsThatHoldZero) {
  // The volumes are the noise's positive parts (> 0); the intervals must reach 0. A 1.5 cm offset over
  // 144 m2 is 2.2 m3 the data cannot tell from a true rise: stated as the residual it is, the interval
  // holds 0 again.
  for (const auto& [offset, residual] : {std::pair{0.0, 0.0}, std::pair{0.015, 0.03}}) {
    const Volume::Summary v = run(flaggedFlatGround(0.02, offset), residual);
    print("removed", 0.0, v.removed_interval);
    print("added", 0.0, v.added_interval);
    EXPECT_GT(v.removed_m3 + v.added_m3, 0.05) << "the noise over 144 m2 gives a volume";
    EXPECT_TRUE(v.removed_interval.contains(0.0)) << "offset " << offset;
    EXPECT_TRUE(v.added_interval.contains(0.0)) << "offset " << offset;
    if (offset == 0.0) {
      EXPECT_GT(v.cells_below_detection, static_cast<int>(0.9 * v.cells.size()));
    }
  }
}

TEST(VolumeInterval, NoChangeDemolitionPairHoldsZero) {
  // The demolition site's second date surveyed twice: two seeds' samplings, holes, outliers and
  // registration residuals of one geometry, through the detector as `volchange detect` runs it.
  scene::SceneOptions options;
  options.scale = 0.5;
  options.point_spacing = 0.2;
  options.dates = 2;
  const scene::Series first = scene::generateDemolitionSeries(options);
  options.seed = 1001;
  const scene::Series again = scene::generateDemolitionSeries(options);
  const PairChange r = comparePair(first.dates[1].cloud, again.dates[1].cloud, PairChangeOptions{});
  std::printf("%s\n%s\n", r.detection.BriefReport().c_str(), r.volume.FullReport().c_str());
  EXPECT_TRUE(r.volume.removed_interval.contains(0.0));
  EXPECT_TRUE(r.volume.added_interval.contains(0.0));
  EXPECT_GT(r.volume.registration_sigma_m, 0.0) << "the detector sees the two residuals";
}

TEST(VolumeInterval, WidensWithTheNoiseAndTheResidualWhileTheVolumesStay) {
  const Volume::Summary quiet = run(flaggedFlatGround(0.01, 0.0)), noisy = run(flaggedFlatGround(0.04, 0.0));
  std::printf("noise %.4f / %.4f m: cells' sigma %.4f / %.4f m3\n", quiet.reference_noise_m, noisy.reference_noise_m,
              quiet.removed_interval.random_sigma_m3, noisy.removed_interval.random_sigma_m3);
  EXPECT_GT(noisy.reference_noise_m, 3.0 * quiet.reference_noise_m) << "each date's noise measured from its cells";
  EXPECT_GT(noisy.removed_interval.random_sigma_m3, 3.0 * quiet.removed_interval.random_sigma_m3);
  EXPECT_GT(noisy.added_interval.hi95(), 3.0 * quiet.added_interval.hi95());

  const Pair p = boxAndHeap(5, 0.02, Eigen::Vector3d::Zero());
  const Volume::Summary q = run(p), r = run(p, 0.05);
  EXPECT_DOUBLE_EQ(r.removed_m3, q.removed_m3);
  EXPECT_DOUBLE_EQ(r.added_m3, q.added_m3);
  EXPECT_NEAR(r.registration_sigma_m, 0.05 / std::sqrt(3.0), 1e-12);
  // The offset is common to every cell: over the box's 48 m2 at least, not averaged over its cells.
  EXPECT_GT(r.removed_interval.systematic_sigma_m3, 48.0 * r.registration_sigma_m);
  EXPECT_GT(r.removed_interval.hi95() - r.removed_interval.lo95(), q.removed_interval.hi95() - q.removed_interval.lo95());
  EXPECT_GT(r.added_interval.hi95() - r.added_interval.lo95(), q.added_interval.hi95() - q.added_interval.lo95());
}

}  // namespace
}  // namespace volchange
