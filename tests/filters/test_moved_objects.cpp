// Small objects that moved (cars gone from a row of parked ones, one arrived) against vegetation that
// sways: the point-level rules must tell a rigid body gone from the ground it stood on from a crown
// swayed beside its old place, and a car gone from between two parked ones from a hole in the other
// date's surface.

#include "synthetic_site.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace volchange {
namespace {

enum Label : std::uint8_t { kStable = 0, kParked = 1, kMoved = 2, kBared = 3, kCrown = 4 };

struct Yard {
  test::LabelledCloud reference, target;
};

/// Twelve bays 2.6 m apart (gaps of 0.8 m between the cars), cars of 1.8 x 4.5 m with a 1.0 m body and a
/// 0.6 m cabin; on the first date the first eleven are taken, on the second the cars of bays 2, 5 and 8
/// have left and one has arrived in bay 11. Two crowns (3 m radius blobs, 6 m up) sway by 0.3 m. Points
/// every 0.2 m, 2 cm noise: the yard family's sampling; the second date's every \p target_spacing m
/// (the families' dates differ in density by x0.5 to x2).
Yard yard(double target_spacing = 0.2) {
  Yard y;
  const double spacing = 0.2, noise = 0.02;
  test::SurfaceSampler first(11, spacing, noise), second(12, target_spacing, noise);
  const double width = 1.8, length = 4.5;
  const auto lo = [&](int bay) { return Eigen::Vector2d(4.0 + 2.6 * bay - width / 2, 8.0 - length / 2); };
  const auto taken = [](int date, int bay) {
    if (date == 0) return bay != 11;
    return bay != 2 && bay != 5 && bay != 8;
  };
  for (int d = 0; d < 2; ++d) {
    test::LabelledCloud& out = d == 0 ? y.reference : y.target;
    test::SurfaceSampler& s = d == 0 || target_spacing == spacing ? first : second;
    const auto onCar = [&](int date, const Eigen::Vector3d& p) {
      for (int bay = 0; bay < 12; ++bay) {
        const Eigen::Vector2d a = lo(bay);
        if (taken(date, bay) && p.x() > a.x() && p.x() < a.x() + width && p.y() > a.y() && p.y() < a.y() + length) return true;
      }
      return false;
    };
    // The ground this date sees (none under its own cars): bared or covered where the other date's car stood.
    s.rectangle(out, {0, 0, 0}, {40, 0, 0}, {0, 30, 0}, kStable, [&](const Eigen::Vector3d& p) { return onCar(d, p) || onCar(1 - d, p); });
    s.rectangle(out, {0, 0, 0}, {40, 0, 0}, {0, 30, 0}, kBared, [&](const Eigen::Vector3d& p) { return onCar(d, p) || !onCar(1 - d, p); });
    for (int bay = 0; bay < 12; ++bay) {
      if (!taken(d, bay)) continue;
      const std::uint8_t l = taken(1 - d, bay) ? kParked : kMoved;
      const Eigen::Vector2d a = lo(bay);
      // The body's roof under the cabin is no surface a survey sees.
      const Eigen::Vector2d c_lo(a.x() + 0.05, a.y() + 1.0), c_hi(a.x() + width - 0.05, a.y() + 3.5);
      s.box(out, {a.x(), a.y(), 0.0}, {a.x() + width, a.y() + length, 1.0}, l, [&](const Eigen::Vector3d& p) {
        return p.z() > 0.99 && p.x() > c_lo.x() && p.x() < c_hi.x() && p.y() > c_lo.y() && p.y() < c_hi.y();
      });
      s.box(out, {c_lo.x(), c_lo.y(), 1.0}, {c_hi.x(), c_hi.y(), 1.6}, l);
    }
    // Crowns: blobs of leaves seen a little inside the envelope, swayed by the wind on each date.
    const Eigen::Vector3d sway = d == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(0.3, 0.1, 0.0);
    for (const Eigen::Vector3d& centre : {Eigen::Vector3d(8.0, 22.0, 6.0), Eigen::Vector3d(28.0, 22.0, 6.0)}) {
      std::mt19937 rng(d == 0 ? 3 : 4);
      std::normal_distribution<double> normal(0.0, 1.0);
      std::uniform_real_distribution<double> unit(0.0, 1.0);
      const double area = 4.0 * M_PI * 3.0 * 3.0;
      const double at = d == 0 ? spacing : target_spacing;
      for (long i = 0, n = std::lround(area / (at * at)); i < n; ++i) {
        Eigen::Vector3d dir(normal(rng), normal(rng), normal(rng));
        dir.normalize();
        out.append(centre + (0.85 + 0.15 * unit(rng)) * 3.0 * dir + sway, kCrown);
      }
    }
  }
  return y;
}

double flagged(const std::vector<std::uint8_t>& ref_flags, const std::vector<std::uint8_t>& tgt_flags, const Yard& y,
               Label which) {
  std::size_t n = 0, f = 0;
  for (int d = 0; d < 2; ++d) {
    const auto& flags = d == 0 ? ref_flags : tgt_flags;
    const auto& label = d == 0 ? y.reference.label : y.target.label;
    for (std::size_t i = 0; i < label.size(); ++i)
      if (label[i] == which) ++n, f += flags[i] != 0;
  }
  return n ? double(f) / double(n) : 0.0;
}

// Measured (leaf 1.25 m): before the level surface under a point (hole test) and the dense body over level
// ground (moving clutter), 0.387 of the moved cars' points found: the hole test took the parked neighbours
// for the rims of a hole in the other date's surface, the clutter rule the cars' faces and edges, scattered
// over two surface distances, for a crown. After, 0.830; parked cars 0.0003, crowns 0.0126 -> 0.0129. The
// issue's 0.90 is not met: most of the rest are the points the clutter rule still takes (the roof's nearest
// point of the other date a parked neighbour). The bared ground is 0.620 either way (its own rules).
TEST(MovedObjects, CarsGoneFromBetweenParkedOnesAreFoundAndSwayingCrownsAreNot) {
  const Yard y = yard();
  HierarchicalOctreeComparator comparator;
  test::compare(comparator, y.reference.cloud, y.target.cloud);
  const auto& rf = comparator.referenceChanged();
  const auto& tf = comparator.targetChanged();
  const double moved = flagged(rf, tf, y, kMoved), parked = flagged(rf, tf, y, kParked);
  const double bared = flagged(rf, tf, y, kBared), crown = flagged(rf, tf, y, kCrown), stable = flagged(rf, tf, y, kStable);
  std::printf("moved cars %.3f, bared ground %.3f, parked cars %.4f, crowns %.4f, stable ground %.4f\n", moved, bared,
              parked, crown, stable);
  EXPECT_GE(moved, 0.80);
  EXPECT_LE(parked, 0.01);
  EXPECT_LE(crown, 0.02);
  EXPECT_LE(stable, 0.005);
}

// The same yard with the second date at half the density (spacing x1.41; the yard family's seeds 1 and 3
// have ratios of 0.54 and 1.86), compared both ways round.
// - The sparse date's moved car (bay 11), the dense date the reference: its faces hold fewer points within
//   two surface distances than the median over both dates, which the moving-clutter rule asked of a rigid
//   body, so they were taken for a crown (now the lower of that and its own date's median:
//   PointStepScales::own_surface_points). Measured 0.832 -> 0.904.
// - The dense date's cars gone from bays 2, 5 and 8, the sparse date the reference (a wider surface
//   distance): the sparse date's ground under them holds too few points within a surface distance of a
//   roof's vertical for a plane, so the hole test took the parked neighbours for a hole's rims (now the
//   cylinder is widened to hold 1.5 kMinPlanePoints of the other date's surface:
//   PointVerdict::levelSurfaceUnder). Measured 0.541 -> 0.793.
TEST(MovedObjects, CarsMovedOnEitherDateAreFoundWhenOneDateIsHalfAsDense) {
  const Yard y = yard(0.2 * std::sqrt(2.0));
  const auto moved = [](std::uint8_t l) { return l == kMoved; };
  ASSERT_GT(std::count(y.target.label.begin(), y.target.label.end(), kMoved), 100);
  HierarchicalOctreeComparator forward, backward;
  test::compare(forward, y.reference.cloud, y.target.cloud);
  test::compare(backward, y.target.cloud, y.reference.cloud);
  const double sparse_moved = test::flaggedFraction(forward.targetChanged(), y.target.label, moved);
  const double dense_moved = test::flaggedFraction(backward.targetChanged(), y.reference.label, moved);
  double parked = 0.0, crown = 0.0;
  for (const auto* c : {&forward, &backward}) {
    const bool fw = c == &forward;
    const auto& dense = fw ? c->referenceChanged() : c->targetChanged();
    const auto& sparse = fw ? c->targetChanged() : c->referenceChanged();
    parked = std::max(parked, flagged(dense, sparse, y, kParked));
    crown = std::max(crown, flagged(dense, sparse, y, kCrown));
  }
  std::printf("moved cars: sparse date's %.3f, dense date's %.3f; parked cars %.4f, crowns %.4f (the worse way round)\n",
              sparse_moved, dense_moved, parked, crown);
  EXPECT_GE(sparse_moved, 0.85);
  EXPECT_GE(dense_moved, 0.75);
  EXPECT_LE(parked, 0.01);
  EXPECT_LE(crown, 0.02);
}

}  // namespace
}  // namespace volchange
