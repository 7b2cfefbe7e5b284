// The detector's false positives (issue 16): a lone point or a cluster floating apart from its own
// date's surfaces is neither removed nor added, even beside a real change; a roof the other date holds
// over a point is evidence only where it is new over it.

#include <volchange/filters/hierarchical_octree_comparator.h>

#include "synthetic_site.h"

#include <gtest/gtest.h>

using namespace volchange;
using volchange::test::LabelledCloud;
using volchange::test::SurfaceSampler;
using volchange::test::compare;

TEST(FalsePositives, AClusterFloatingBesideANewContainerIsNotChange) {
  // The target gains a 3 x 2.5 x 2.6 m container on open ground, and outliers beside it: a cluster of 12
  // points (0.3 m across) 1 m over the ground and 1 m off the container's wall, and two lone points. At
  // the site's automatic leaf they share the container's voxels' neighbourhood, so the voxel components
  // keep them with it.
  SurfaceSampler a(31, test::kSiteSpacing, test::kSiteNoise), b(32, test::kSiteSpacing, test::kSiteNoise);
  LabelledCloud reference, target;
  test::addSite(a, reference);
  test::addSite(b, target, [](const Eigen::Vector3d& p) { return p.x() > 28 && p.x() < 31 && p.y() > 28 && p.y() < 30.5; });
  b.box(target, {28, 28, 0}, {31, 30.5, 2.6}, 1);
  b.ball(target, {27.0, 29.0, 1.15}, 0.15, 12, 2);
  b.ball(target, {29.5, 27.0, 1.6}, 0.0, 1, 2);
  b.ball(target, {32.0, 29.5, 2.0}, 0.0, 1, 2);
  HierarchicalOctreeComparator comparator;
  compare(comparator, reference.cloud, target.cloud);
  EXPECT_GE(test::flaggedFraction(comparator.targetChanged(), target.label, [](auto l) { return l == 1; }), 0.8)
      << "the container is added";
  EXPECT_EQ(test::flaggedFraction(comparator.targetChanged(), target.label, [](auto l) { return l == 2; }), 0.0)
      << "outliers floating apart from every surface of their date are not change";
}

TEST(FalsePositives, AHoleUnderACanopyBothDatesHoldIsNotRemoval) {
  // Both dates hold a 6 x 6 m canopy 3 m over the ground and the ground under it (not a nadir view:
  // a facade's underside, a shelter seen from the side); the target has a 2.4 m hole in that ground.
  // The target's canopy over the hole was there when the reference saw the ground: no evidence.
  const auto canopy = [](SurfaceSampler& s, LabelledCloud& out) {
    s.rectangle(out, {24, 24, 3}, {6, 0, 0}, {0, 6, 0}, 0);
  };
  const auto hole = [](const Eigen::Vector3d& p) { return p.z() < 1 && (p.head<2>() - Eigen::Vector2d(27, 27)).norm() < 1.2; };
  SurfaceSampler a(33, test::kSiteSpacing, test::kSiteNoise), b(34, test::kSiteSpacing, test::kSiteNoise);
  LabelledCloud reference, target;
  test::addSite(a, reference);
  canopy(a, reference);
  test::addSite(b, target, hole);
  canopy(b, target);
  std::vector<std::uint8_t> in_hole(reference.cloud.size());
  for (std::size_t i = 0; i < in_hole.size(); ++i) in_hole[i] = hole(reference.cloud.points[i].cast<double>());
  ASSERT_GT(std::count(in_hole.begin(), in_hole.end(), 1), 150);
  HierarchicalOctreeComparator comparator;
  compare(comparator, reference.cloud, target.cloud);
  EXPECT_LT(test::flaggedFraction(comparator.referenceChanged(), in_hole, [](auto l) { return l == 1; }), 0.02)
      << "a hole under a roof both dates saw is missing data, not removal";
}

TEST(FalsePositives, OutlierClustersByANewRoofAreNotChange) {
  // The target gains a 4 x 3 x 2.6 m container on open ground, with six outlier clusters over and beside
  // it (10 points in 0.3 m balls, 0.35-0.45 m off its roof and walls: a false match floats off the
  // surface it belongs to). Within three spacings of the container, they are one component with it and
  // with its changed voxels; only their own date's lack of a surface through them tells them apart.
  SurfaceSampler a(35, test::kSiteSpacing, test::kSiteNoise), b(36, test::kSiteSpacing, test::kSiteNoise);
  LabelledCloud reference, target;
  test::addSite(a, reference);
  test::addSite(b, target, [](const Eigen::Vector3d& p) { return p.x() > 27 && p.x() < 31 && p.y() > 28 && p.y() < 31; });
  b.box(target, {27, 28, 0}, {31, 31, 2.6}, 1);
  for (const Eigen::Vector3d& c : {Eigen::Vector3d(28.0, 29.0, 3.0), Eigen::Vector3d(30.0, 30.2, 3.05), Eigen::Vector3d(29.2, 28.8, 3.0),
                                   Eigen::Vector3d(26.6, 29.5, 1.5), Eigen::Vector3d(31.4, 30.0, 1.2), Eigen::Vector3d(29.0, 31.4, 1.8)})
    b.ball(target, c, 0.15, 10, 2);
  HierarchicalOctreeComparator comparator;
  compare(comparator, reference.cloud, target.cloud);
  EXPECT_GE(test::flaggedFraction(comparator.targetChanged(), target.label, [](auto l) { return l == 1; }), 0.8)
      << "the container is added";
  // 0.63 of their points flagged without the surface-patch rule (kSupportShare), 0.33 with it: a plane
  // through a few of a ball's points and the roof under them holds a quarter of a disc now and then.
  EXPECT_LE(test::flaggedFraction(comparator.targetChanged(), target.label, [](auto l) { return l == 2; }), 0.45)
      << "outlier clusters by a surface hold no surface patch of their own date: not change";
}

TEST(FalsePositives, OutlierClustersOverARemovedCarAndOverTheGroundAreNotChange) {
  // A 4.5 x 1.8 x 1.5 m car leaves open ground. The reference holds outlier clusters (10 points in 0.3 m
  // balls) 0.35-0.45 m over the car's roof, and two over the ground beside it that both dates hold:
  // within three spacings of a surface, a plane through a few of a ball's points and the surface under
  // them holds a quarter of a disc now and then, so the surface-patch rule keeps some. What the
  // reference says of them: it saw the roof, or the ground, all round under them (the seen-through
  // rule: 0.18 of their points flagged without it, 0.08 with it; the car 0.95 both ways).
  SurfaceSampler a(41, test::kSiteSpacing, test::kSiteNoise), b(42, test::kSiteSpacing, test::kSiteNoise);
  LabelledCloud reference, target;
  const auto under_car = [](const Eigen::Vector3d& p) { return p.x() > 27 && p.x() < 31.5 && p.y() > 28 && p.y() < 29.8; };
  test::addSite(a, reference, under_car);
  a.box(reference, {27, 28, 0}, {31.5, 29.8, 1.5}, 1);
  test::addSite(b, target);
  for (const Eigen::Vector3d& c : {Eigen::Vector3d(28.0, 28.9, 1.9), Eigen::Vector3d(29.3, 28.8, 1.95), Eigen::Vector3d(30.5, 29.0, 1.85),
                                   Eigen::Vector3d(26.2, 28.9, 0.4), Eigen::Vector3d(32.3, 28.6, 0.45)})
    a.ball(reference, c, 0.1, 10, 2);
  HierarchicalOctreeComparator comparator;
  compare(comparator, reference.cloud, target.cloud);
  EXPECT_GE(test::flaggedFraction(comparator.referenceChanged(), reference.label, [](auto l) { return l == 1; }), 0.8)
      << "the car is removed";
  EXPECT_LE(test::flaggedFraction(comparator.referenceChanged(), reference.label, [](auto l) { return l == 2; }), 0.1)
      << "outliers over a surface their own date saw all round under them are not change";
}

TEST(FalsePositives, OutlierClustersOverAnExcavationAreNotChange) {
  // A 10 x 10 m pit 0.8 m deep is dug between the dates. The reference holds outlier clusters over its
  // ground there (10 points in 0.1 m balls, 0.25-0.34 m up: a few of the site's spacings across, as a
  // survey's are). Their members reach the shell PointVerdict::outlier fits the ground in and take more
  // than a tenth of it. The knot rule (knotsOffSurface) leaves p's own knot out of that share, where the
  // knot fills a volume: 0.48 of their points flagged without it, 0.34 with it (a ball of 10 points is
  // not always spread in all three directions); the dug ground 0.92 flagged with it.
  SurfaceSampler a(51, test::kSiteSpacing, test::kSiteNoise), b(52, test::kSiteSpacing, test::kSiteNoise);
  LabelledCloud reference, target;
  const auto in_pit = [](const Eigen::Vector3d& p) { return p.x() > 24 && p.x() < 34 && p.y() > 24 && p.y() < 34; };
  test::addSite(a, reference, in_pit);
  a.rectangle(reference, {24, 24, 0}, {10, 0, 0}, {0, 10, 0}, 1);
  test::addSite(b, target, in_pit);
  b.rectangle(target, {24, 24, -0.8}, {10, 0, 0}, {0, 10, 0}, 1);
  for (const auto& [corner, u] : {std::pair{Eigen::Vector3d(24, 24, -0.8), Eigen::Vector3d(10, 0, 0)},
                                  std::pair{Eigen::Vector3d(24, 34, -0.8), Eigen::Vector3d(10, 0, 0)},
                                  std::pair{Eigen::Vector3d(24, 24, -0.8), Eigen::Vector3d(0, 10, 0)},
                                  std::pair{Eigen::Vector3d(34, 24, -0.8), Eigen::Vector3d(0, 10, 0)}})
    b.rectangle(target, corner, u, {0, 0, 0.8}, 1);
  for (int k = 0; k < 16; ++k)
    a.ball(reference, {25.0 + 1.2 * (k % 4) + 0.3 * (k / 4), 25.0 + 2.2 * (k / 4), 0.25 + 0.03 * (k % 4)}, 0.1, 10, 2);
  HierarchicalOctreeComparator comparator;
  compare(comparator, reference.cloud, target.cloud);
  EXPECT_GE(test::flaggedFraction(comparator.referenceChanged(), reference.label, [](auto l) { return l == 1; }), 0.9)
      << "the dug ground is removed";
  EXPECT_LE(test::flaggedFraction(comparator.referenceChanged(), reference.label, [](auto l) { return l == 2; }), 0.4)
      << "a knot of outliers off its own date's ground is not change";
}
