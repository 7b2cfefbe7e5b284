// Ground newly bared (a car or a pallet stack gone from its bay) and newly covered (one arrived), against
// ground the other date simply did not see (occlusion holes in the open, at a parked car's side, under a
// crown): the first is change, the second is not (missing data is not removal).

#include "synthetic_site.h"

#include <gtest/gtest.h>

#include <cmath>

namespace volchange {
namespace {

enum Label : std::uint8_t { kStable = 0, kObject = 1, kChangedGround = 2, kRim = 3, kUnseen = 4, kCrown = 5 };

struct Pair {
  test::LabelledCloud reference, target;
};

struct Hole {
  Eigen::Vector3d centre;
  double radius;
  bool contains(const Eigen::Vector3d& p) const { return (p - centre).norm() < radius; }
};

/// A row of twelve bays 2.6 m apart: cars of 1.8 x 4.5 m (a 1.0 m body, a 0.6 m cabin) and, in bays 3 and 9,
/// pallet stacks of 1.2 x 1.0 x 1.4 m. On the first date bays 0-10 are taken; on the second, bays 2, 3, 5
/// and 8 are empty and bay 11 taken. The second date has occlusion holes: one in the open ground, one at the
/// foot of the parked car of bay 0, one in the ground under a crown (3 m blob, 6 m up, swayed 0.3 m). Points
/// every 0.2 m, 2 cm noise (the yard family's sampling). Ground within 0.1 m of the other date's footprint
/// (the truth's tau of the families, 3 noise + residual) is the rim, in neither count.
Pair site() {
  Pair y;
  const double spacing = 0.2, noise = 0.02, rim = 0.1;
  test::SurfaceSampler s(17, spacing, noise);
  struct Footprint {
    Eigen::Vector2d lo, hi;
    double height;
  };
  const auto footprint = [](int bay) {
    const double x = 4.0 + 2.6 * bay;
    if (bay == 3 || bay == 9) return Footprint{{x - 0.6, 7.5}, {x + 0.6, 8.5}, 1.4};
    return Footprint{{x - 0.9, 8.0 - 2.25}, {x + 0.9, 8.0 + 2.25}, 1.0};
  };
  const auto taken = [](int date, int bay) {
    if (date == 0) return bay != 11;
    return bay != 2 && bay != 3 && bay != 5 && bay != 8;
  };
  const Hole holes[] = {{{30.0, 24.0, 0.0}, 1.5}, {{4.0 + 0.9, 8.0, 0.3}, 1.0}, {{20.0, 22.0, 0.0}, 1.5}};
  const auto inHole = [&](int date, const Eigen::Vector3d& p) {
    if (date == 0) return false;
    for (const Hole& h : holes)
      if (h.contains(p)) return true;
    return false;
  };
  // How far inside date's footprints p lies (negative: outside all).
  const auto inside = [&](int date, const Eigen::Vector3d& p) {
    double best = -1e9;
    for (int bay = 0; bay < 12; ++bay) {
      if (!taken(date, bay)) continue;
      const Footprint f = footprint(bay);
      best = std::max(best, std::min({p.x() - f.lo.x(), f.hi.x() - p.x(), p.y() - f.lo.y(), f.hi.y() - p.y()}));
    }
    return best;
  };
  for (int d = 0; d < 2; ++d) {
    test::LabelledCloud& out = d == 0 ? y.reference : y.target;
    for (const Label l : {kStable, kChangedGround, kRim, kUnseen}) {
      s.rectangle(out, {0, 0, 0}, {40, 0, 0}, {0, 30, 0}, l, [&](const Eigen::Vector3d& p) {
        if (inside(d, p) > 0.0 || inHole(d, p)) return true;  // under this date's objects, or not seen
        const double covered = inside(1 - d, p);
        Label is = covered > rim ? kChangedGround : covered > -rim ? kRim : kStable;
        if (is == kStable && inHole(1 - d, p)) is = kUnseen;
        return is != l;
      });
    }
    for (int bay = 0; bay < 12; ++bay) {
      if (!taken(d, bay)) continue;
      const Footprint f = footprint(bay);
      const auto skip = [&](const Eigen::Vector3d& p) { return inHole(d, p); };
      s.box(out, {f.lo.x(), f.lo.y(), 0.0}, {f.hi.x(), f.hi.y(), f.height}, kObject, skip);
      if (f.height < 1.2)
        s.box(out, {f.lo.x() + 0.05, f.lo.y() + 1.0, 1.0}, {f.hi.x() - 0.05, f.lo.y() + 3.5, 1.6}, kObject, skip);
    }
    const Eigen::Vector3d sway = d == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(0.3, 0.1, 0.0);
    std::mt19937 rng(d == 0 ? 5 : 6);
    std::normal_distribution<double> normal(0.0, 1.0);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const Eigen::Vector3d centre(20.0, 22.0, 6.0);
    for (long i = 0, n = std::lround(4.0 * M_PI * 9.0 / (spacing * spacing)); i < n; ++i) {
      Eigen::Vector3d dir(normal(rng), normal(rng), normal(rng));
      dir.normalize();
      out.append(centre + (0.85 + 0.15 * unit(rng)) * 3.0 * dir + sway, kCrown);
    }
  }
  return y;
}

/// The share of both dates' points labelled \p which that are flagged.
double flagged(const HierarchicalOctreeComparator& c, const Pair& y, Label which) {
  return test::flaggedInBoth(c, y.reference, y.target, which);
}

// Measured: before the other date's cover over a point's column (PointVerdict::underCover), 0.657 of the
// bared and covered ground found: the nearness rules kept the ground within a surface distance of the
// other date's car side or of its ground beyond the footprint, and the hole test took that ground for the
// rims of a hole (under the cars' middles too, where a cabin's wall rises from the roof over the point).
// After, 0.807; the ground the other date did not see 0.0000 either way, stable ground 0.0001, the crown
// 0.0104. Most of the rest lies within half a surface distance of the other date's car side.
TEST(GroundChange, BaredAndCoveredGroundIsFoundAndUnseenGroundIsNot) {
  const Pair y = site();
  HierarchicalOctreeComparator comparator;
  test::compare(comparator, y.reference.cloud, y.target.cloud);
  const double changed = flagged(comparator, y, kChangedGround), unseen = flagged(comparator, y, kUnseen);
  const double stable = flagged(comparator, y, kStable), crown = flagged(comparator, y, kCrown);
  std::printf("bared / covered ground %.3f, unseen ground %.4f, stable ground %.4f, crown %.4f\n", changed, unseen, stable,
              crown);
  EXPECT_GE(changed, 0.78);
  EXPECT_LE(unseen, 0.01);
  EXPECT_LE(stable, 0.005);
  EXPECT_LE(crown, 0.02);
}

}  // namespace
}  // namespace volchange
