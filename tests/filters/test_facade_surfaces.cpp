// New surfaces on a facade surveyed from the front (the facade family's kind of change: a balcony added):
// the survey looks along the level axis its walls face, so the vertical column is no line of sight, and a
// balcony's floor, top and sides run along the line of sight, where the walk along their own normals
// meets nothing. The other date's facade they end on is the evidence; a hole in the other date's view of
// a balcony that stood on both dates is not.

#include "synthetic_site.h"

#include <gtest/gtest.h>

#include <cstdio>

namespace volchange {
namespace {

enum Label : std::uint8_t { kStable = 0, kFront = 1, kAlong = 2, kCovered = 3, kStableBalcony = 4, kOverHole = 5 };

struct Facade {
  test::LabelledCloud reference, target;
};

/// A 10 x 8 m wall in the plane y = 0, seen from -y, with no ground in front (as the facade family: its
/// ground is the backdrop, and a level ground under a balcony would give the column rules a view). A
/// balcony (3 x 1.2 m, 1.1 m high: front, floor, top and sides) is added on the second date at x 2-5, z
/// 2.2-3.3; another at x 6-9, z 4.2-5.3 stands on both dates, and the first date did not see the part of
/// its top over x 7-8 (an occlusion hole). Points every 0.04 m, 5 mm noise: the facade family's sampling.
Facade facade() {
  Facade f;
  test::SurfaceSampler s(17, 0.04, 0.005);
  struct Box {
    double x0, x1, z0, z1;
  };
  const Box added{2.0, 5.0, 2.2, 3.3}, stood{6.0, 9.0, 4.2, 5.3};
  const double depth = 1.2;
  const auto behind = [](const Box& b, const Eigen::Vector3d& p) { return p.x() > b.x0 && p.x() < b.x1 && p.z() > b.z0 && p.z() < b.z1; };
  const auto balcony = [&](test::LabelledCloud& out, const Box& b, std::uint8_t front, std::uint8_t along, const test::Mask& skip_top) {
    const double w = b.x1 - b.x0, h = b.z1 - b.z0;
    s.rectangle(out, {b.x0, -depth, b.z0}, {w, 0, 0}, {0, 0, h}, front);
    s.rectangle(out, {b.x0, -depth, b.z0}, {w, 0, 0}, {0, depth, 0}, along);            // floor (its underside)
    s.rectangle(out, {b.x0, -depth, b.z1}, {w, 0, 0}, {0, depth, 0}, along, skip_top);  // top
    s.rectangle(out, {b.x0, -depth, b.z0}, {0, depth, 0}, {0, 0, h}, along);            // sides
    s.rectangle(out, {b.x1, -depth, b.z0}, {0, depth, 0}, {0, 0, h}, along);
  };
  for (int d = 0; d < 2; ++d) {
    test::LabelledCloud& out = d == 0 ? f.reference : f.target;
    // The wall: behind the stable balcony on neither date, behind the added one on the first only.
    s.rectangle(out, {0, 0, 0}, {10, 0, 0}, {0, 0, 8}, kStable,
                [&](const Eigen::Vector3d& p) { return behind(stood, p) || behind(added, p); });
    s.rectangle(out, {0, 0, 0}, {10, 0, 0}, {0, 0, 8}, kCovered,
                [&](const Eigen::Vector3d& p) { return d == 1 || !behind(added, p); });
    if (d == 1) balcony(out, added, kFront, kAlong, {});
    // The stable balcony; its top over x 7-8 unseen on the first date, labelled on the second.
    balcony(out, stood, kStableBalcony, kStableBalcony, [&](const Eigen::Vector3d& p) { return p.x() > 7.0 && p.x() < 8.0; });
    if (d == 0) continue;
    s.rectangle(out, {7.0, -depth, stood.z1}, {1.0, 0, 0}, {0, depth, 0}, kOverHole);
  }
  return f;
}

// Measured (leaf 0.313 m, surface distance 0.061 m): before the walk along the facing axis, the added
// balcony's front 0.756 and its floor, top and sides 0.051 found (the walk along their normals meets
// nothing, their columns hold no other date); after, 0.871 and 0.768; the standing balcony and the wall
// 0 either way. The hole in the first date's view of the standing balcony's top is a hole of that date's
// top going on both sides of it (PointVerdict::bracketedAlongPlane): with a ground strip in front, the
// walk without that test flagged 0.815 of the points over it, with it 0.635, as without the walk (the
// column's level surface under those points, the first date's balcony floor: not this rule's).
TEST(FacadeSurfaces, ABalconysFloorAndSidesAreFoundAndAHoleInAStandingOneIsNot) {
  const Facade f = facade();
  HierarchicalOctreeComparator comparator;
  test::compare(comparator, f.reference.cloud, f.target.cloud);
  // Both dates' flags and labels, one after the other.
  std::vector<std::uint8_t> flags = comparator.referenceChanged(), labels = f.reference.label;
  flags.insert(flags.end(), comparator.targetChanged().begin(), comparator.targetChanged().end());
  labels.insert(labels.end(), f.target.label.begin(), f.target.label.end());
  const auto flagged = [&](Label which) { return test::flaggedFraction(flags, labels, [&](std::uint8_t l) { return l == which; }); };
  const double front = flagged(kFront), along = flagged(kAlong), covered = flagged(kCovered), stable = flagged(kStable);
  const double standing = flagged(kStableBalcony), over_hole = flagged(kOverHole);
  std::printf("added balcony: front %.3f, floor / top / sides %.3f; wall it covers %.3f; stable %.4f, standing balcony "
              "%.4f, its top over the first date's hole %.4f\n",
              front, along, covered, stable, standing, over_hole);
  EXPECT_GE(front, 0.8);
  EXPECT_GE(along, 0.6);
  EXPECT_LE(stable, 0.005);
  EXPECT_LE(standing, 0.01);
  EXPECT_LE(over_hole, 0.02);
}

// A new balcony's points by its edges (within 2.5 point spacings of another of its faces or of the wall):
// there a point's neighbourhood over two surface distances holds two faces, no plane, and the walk along
// the facing axis ran along the adjacent face, whose own points it took for an occluder in front of the
// point. Measured (the scene above): before PointVerdict::displacedAlong's walk along p's own surface,
// the edges 0.275 found, the faces away from them 0.961; after, 0.796 and 0.965 (and the test above:
// front 0.871 -> 0.943, floor / top / sides 0.768 -> 0.917).
TEST(FacadeSurfaces, ANewBalconysEdgesAreFound) {
  const Facade f = facade();
  HierarchicalOctreeComparator comparator;
  test::compare(comparator, f.reference.cloud, f.target.cloud);
  // The added balcony: x 2-5, y -1.2-0, z 2.2-3.3 (see facade()).
  const Eigen::Vector3d lo(2.0, -1.2, 2.2), hi(5.0, 0.0, 3.3);
  constexpr double kEdge = 2.5 * 0.04;
  std::size_t edge = 0, edge_found = 0, inner = 0, inner_found = 0;
  for (std::size_t i = 0; i < f.target.label.size(); ++i) {
    if (f.target.label[i] != kFront && f.target.label[i] != kAlong) continue;
    const Eigen::Vector3d p = f.target.cloud.points[i].cast<double>() + f.target.cloud.shift;
    int near_bounds = 0;  // the coordinates within kEdge of a bound: 1 on a face, 2 by an edge
    for (int a = 0; a < 3; ++a) near_bounds += std::min(std::abs(p[a] - lo[a]), std::abs(p[a] - hi[a])) < kEdge;
    const bool found = comparator.targetChanged()[i] != 0;
    (near_bounds >= 2 ? edge : inner) += 1;
    (near_bounds >= 2 ? edge_found : inner_found) += found;
  }
  const double at_edges = double(edge_found) / double(edge), away = double(inner_found) / double(inner);
  std::printf("added balcony: %zu points by its edges, %.3f found; %zu away from them, %.3f found\n", edge, at_edges, inner, away);
  EXPECT_GE(at_edges, 0.7);
  EXPECT_GE(away, 0.8);
}

// Nothing changed on a facade with a canopy (a slab 6 x 1.5 m, 0.2 m thick, 3 m up), surveyed twice from the
// front; the second date did not see the canopy's underside by one of its corners (x 2-3.5, the front 1 m:
// an occlusion hole reaching two of its edges). A survey along a level axis sees an underside from below,
// never along the vertical: the other date's canopy top over those points, which their own date saw as
// well, says nothing of whether their place was seen (PointVerdict::seenFromAbove). Measured: before,
// 0.259 of the first date's underside over the hole flagged; after, 0. (The facade family's controls,
// seeds 1-3: 238 / 0 / 0 points flagged before, all but 2 of seed 1's on the building's underside; 0 after.)
TEST(FacadeSurfaces, AHoleInACanopysUndersideIsNotChange) {
  enum : std::uint8_t { kOther = 0, kUnderHole = 1 };
  test::SurfaceSampler s(23, 0.04, 0.005);
  test::LabelledCloud dates[2];
  const auto in_hole = [](const Eigen::Vector3d& p) { return p.x() < 3.5 && p.y() < -0.5; };
  for (int d = 0; d < 2; ++d) {
    test::LabelledCloud& out = dates[d];
    // The wall, but where the canopy stands against it.
    s.rectangle(out, {0, 0, 0}, {10, 0, 0}, {0, 0, 8}, kOther,
                [](const Eigen::Vector3d& p) { return p.x() > 2.0 && p.x() < 8.0 && p.z() > 3.0 && p.z() < 3.2; });
    s.rectangle(out, {2, -1.5, 3.2}, {6, 0, 0}, {0, 1.5, 0}, kOther);  // top
    s.rectangle(out, {2, -1.5, 3.0}, {6, 0, 0}, {0, 0, 0.2}, kOther);  // front
    s.rectangle(out, {2, -1.5, 3.0}, {0, 1.5, 0}, {0, 0, 0.2}, kOther);  // sides
    s.rectangle(out, {8, -1.5, 3.0}, {0, 1.5, 0}, {0, 0, 0.2}, kOther);
    if (d == 0) {
      s.rectangle(out, {2, -1.5, 3.0}, {6, 0, 0}, {0, 1.5, 0}, kOther, in_hole);  // the underside, but over the hole
      s.rectangle(out, {2, -1.5, 3.0}, {6, 0, 0}, {0, 1.5, 0}, kUnderHole, [&](const Eigen::Vector3d& p) { return !in_hole(p); });
    } else {
      s.rectangle(out, {2, -1.5, 3.0}, {6, 0, 0}, {0, 1.5, 0}, kOther, in_hole);
    }
  }
  HierarchicalOctreeComparator comparator;
  test::compare(comparator, dates[0].cloud, dates[1].cloud);
  const double over_hole = test::flaggedFraction(comparator.referenceChanged(), dates[0].label,
                                                 [](std::uint8_t l) { return l == kUnderHole; });
  const double rest = test::flaggedInBoth(comparator, dates[0], dates[1], kOther);
  std::printf("no change: the underside over the other date's hole %.4f flagged, the rest %.4f\n", over_hole, rest);
  EXPECT_LE(over_hole, 0.01);
  EXPECT_LE(rest, 0.001);
}

}  // namespace
}  // namespace volchange
