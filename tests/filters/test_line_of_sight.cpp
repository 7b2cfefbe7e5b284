// The free-space evidence along each point's line of sight (Options::line_of_sight): a street-level survey
// of a facade, where the vertical is not the line of sight. A wall built in front of the facade hides part
// of it (and of the ground) from the second date's cameras: the wall is change (added), the surfaces it
// hides are missing data, not removal. The clouds carry normals facing the cameras, as volchange densify
// writes them.

#include <volchange/filters/hierarchical_octree_comparator.h>

#include "synthetic_site.h"

#include <gtest/gtest.h>

#include <vector>

using namespace volchange;
using volchange::test::LabelledCloud;
using volchange::test::SurfaceSampler;

namespace {

/// A street-level survey of a facade (y = 10, x in [0, 20]) and the street's ground (y in [-3, 10]), and a
/// wall built in the second date in front of the facade (at y = wall_y, x in [7, 13], z in [wall_z0,
/// wall_z1]). A date keeps a point that at least \p views of its cameras see (a dense matcher needs a few
/// views to agree).
struct Street {
  std::vector<Eigen::Vector3d> cameras;
  double wall_y = 3.0, wall_z0 = 0.0, wall_z1 = 4.0;
  double facade_height = 10.0;
  int views = 1;

  bool behindWall(const Eigen::Vector3d& camera, const Eigen::Vector3d& x) const {
    if (x.y() <= wall_y + 0.05) return false;
    const double t = (wall_y - camera.y()) / (x.y() - camera.y());
    const Eigen::Vector3d at = camera + t * (x - camera);
    return at.x() >= 7.0 && at.x() <= 13.0 && at.z() >= wall_z0 && at.z() <= wall_z1;
  }
  /// Seen past the wall by fewer than \p views cameras: the second date has no point there.
  bool hidden(const Eigen::Vector3d& x) const {
    int seen = 0;
    for (const auto& c : cameras) seen += behindWall(c, x) ? 0 : 1;
    return seen < views;
  }
};

// Cameras along the street, 13 m from the facade, at eye height; the wall stands on the ground, 7 m in front
// of the facade: what it hides from every camera lies behind it along the facade's normal.
Street frontal() { return {{Eigen::Vector3d(4, -3, 1.5), Eigen::Vector3d(10, -3, 1.5), Eigen::Vector3d(16, -3, 1.5)}}; }

/// The facade and the ground, with normals facing the cameras; the wall too when \p with_wall (0.3 m thick
/// when it stands on the ground; a painted sheet when it floats), and then without what it hides. The wall's
/// points are labelled 1; without the wall, the points it hides are labelled 2, those under its footprint 3.
LabelledCloud street(const Street& scene, std::uint32_t seed, bool with_wall) {
  SurfaceSampler s(seed, test::kSiteSpacing, test::kSiteNoise);
  LabelledCloud out;
  const test::Mask hidden = [&](const Eigen::Vector3d& p) { return with_wall && scene.hidden(p); };
  s.rectangle(out, {0, 10, 0}, {20, 0, 0}, {0, 0, scene.facade_height}, 0, hidden);
  const std::size_t facade = out.cloud.size();
  s.rectangle(out, {0, -3, 0}, {20, 0, 0}, {0, 13, 0}, 0, hidden);
  const std::size_t ground = out.cloud.size();
  const double height = scene.wall_z1 - scene.wall_z0;
  const bool standing = scene.wall_z0 <= 0.0;
  if (with_wall) {
    s.rectangle(out, {7, scene.wall_y, scene.wall_z0}, {6, 0, 0}, {0, 0, height}, 1);
    if (standing) s.rectangle(out, {7, scene.wall_y + 0.3, scene.wall_z1}, {6, 0, 0}, {0, -0.3, 0}, 1);  // its top
  }
  // The ground under the wall's footprint (and a spacing about it) is where the wall stands, not hidden.
  const auto underWall = [&](const Eigen::Vector3d& p) {
    return standing && p.x() > 7.0 - test::kSiteSpacing && p.x() < 13.0 + test::kSiteSpacing &&
           p.y() < scene.wall_y + 0.3 + test::kSiteSpacing;
  };
  for (std::size_t i = 0; i < out.cloud.size(); ++i) {
    const Eigen::Vector3d p = out.cloud.points[i].cast<double>();
    if (!with_wall && out.label[i] == 0 && scene.hidden(p)) out.label[i] = underWall(p) ? 3 : 2;
  }
  auto& nx = out.cloud.addField("nx", FieldType::Float32);
  auto& ny = out.cloud.addField("ny", FieldType::Float32);
  auto& nz = out.cloud.addField("nz", FieldType::Float32);
  for (std::size_t i = 0; i < out.cloud.size(); ++i) {
    const bool level = (i >= facade && i < ground) || (out.label[i] == 1 && out.cloud.points[i].z() > scene.wall_z1 - 0.05f);
    (level ? nz : ny).values[i] = level ? 1.0 : -1.0;
    (void)nx;
  }
  return out;
}

double flagged(const std::vector<std::uint8_t>& changed, const LabelledCloud& c, std::uint8_t label) {
  return test::flaggedFraction(changed, c.label, [=](std::uint8_t l) { return l == label; });
}

/// The same over the points of \p label on the facade (y > 9.5) or off it.
double flaggedOn(const std::vector<std::uint8_t>& changed, const LabelledCloud& c, std::uint8_t label, bool facade) {
  std::size_t n = 0, k = 0;
  for (std::size_t i = 0; i < c.label.size(); ++i)
    if (c.label[i] == label && (c.cloud.points[i].y() > 9.5f) == facade) ++n, k += changed[i];
  return n ? static_cast<double>(k) / static_cast<double>(n) : 0.0;
}

}  // namespace

TEST(LineOfSight, AWallBuiltInFrontOfAFacadeIsChangeAndWhatItHidesIsNot) {
  const LabelledCloud before = street(frontal(), 31, false), after = street(frontal(), 32, true);
  std::size_t hidden = 0;
  for (auto l : before.label) hidden += l == 2;
  ASSERT_GT(hidden, 500u);
  using Sight = HierarchicalOctreeComparator::Options::LineOfSight;
  for (const Sight sight : {Sight::Automatic, Sight::Vertical}) {
    HierarchicalOctreeComparator comparator;
    HierarchicalOctreeComparator::Options options;
    options.line_of_sight = sight;
    const auto summary = test::compare(comparator, before.cloud, after.cloud, options);
    const double wall = flagged(comparator.targetChanged(), after, 1);
    const double covered = flagged(comparator.referenceChanged(), before, 2);
    const double rest = flagged(comparator.referenceChanged(), before, 0);
    std::cout << "wall flagged " << wall << ", hidden " << covered << ", rest " << rest << "\n";
    if (sight == Sight::Automatic) {  // measured: 0.963, 0.013, 0.0002
      EXPECT_EQ(summary.reference_sight.rfind("normals", 0), 0u) << summary.reference_sight;
      EXPECT_GE(wall, 0.9);
      // The hidden ground faces up and keeps the column's rules (the revealed ground of nadir surveys):
      // what is flagged of the hidden surfaces is ground by the wall's foot, none of the facade.
      EXPECT_LE(covered, 0.02);
      EXPECT_LE(flaggedOn(comparator.referenceChanged(), before, 2, /*facade=*/true), 0.0);
      EXPECT_LE(rest, 0.005);
    }  // the vertical, for the record: 0.981, 0.013, 0.0002 (on Strecha's images the hidden facade's 59%)
  }
}

TEST(LineOfSight, AWallRemovedFromBeforeAFacadeIsChangeAndWhatItRevealsIsNot) {
  // The same dates the other way: the wall is gone, the facade and ground it hid are seen again.
  const LabelledCloud before = street(frontal(), 33, true), after = street(frontal(), 34, false);
  HierarchicalOctreeComparator comparator;
  test::compare(comparator, before.cloud, after.cloud);
  const double wall = flagged(comparator.referenceChanged(), before, 1);
  const double revealed = flagged(comparator.targetChanged(), after, 2);
  const double rest = flagged(comparator.targetChanged(), after, 0);
  std::cout << "wall flagged " << wall << ", revealed " << revealed << ", rest " << rest << "\n";
  EXPECT_GE(wall, 0.9);  // measured: 0.954, 0.009, 0.0002
  EXPECT_LE(revealed, 0.02);  // the revealed ground, as above; none of the facade
  EXPECT_LE(flaggedOn(comparator.targetChanged(), after, 2, /*facade=*/true), 0.0);
  EXPECT_LE(rest, 0.005);
}

TEST(LineOfSight, NormalsNotOrientedLeaveTheVertical) {
  // Normals of either sign (fitted without a viewpoint) say nothing of the sensor.
  LabelledCloud before = street(frontal(), 35, false);
  const LabelledCloud after = street(frontal(), 36, true);
  ScalarField* ny = before.cloud.field("ny");
  ScalarField* nz = before.cloud.field("nz");
  for (std::size_t i = 0; i < before.cloud.size(); i += 2) ny->values[i] = -ny->values[i], nz->values[i] = -nz->values[i];
  HierarchicalOctreeComparator comparator;
  const auto summary = test::compare(comparator, before.cloud, after.cloud);
  EXPECT_EQ(summary.reference_sight.rfind("vertical", 0), 0u) << summary.reference_sight;
  EXPECT_EQ(summary.target_sight.rfind("normals", 0), 0u) << summary.target_sight;
}

TEST(LineOfSight, WhatAWallHidesFromObliqueCamerasIsNotRemoval) {
  // The Strecha change case in small: a sheet painted in the air 2 m in front of the facade, the cameras all
  // to its left (oblique to the facade, as a set's arc of views is), a point kept where two of the three see
  // it. The facade the sheet hides runs up to its top and 2.4 m to the right of the sheet, wider than the
  // largest hole: the lines of sight to it pass through the sheet 40-60 degrees off the facade's normal, where
  // a cone about the normal does not reach, and the facade below it is all the second date's column holds.
  Street oblique;
  oblique.cameras = {Eigen::Vector3d(-10, -3, 1.5), Eigen::Vector3d(-4, -3, 1.5), Eigen::Vector3d(2, -3, 1.5)};
  oblique.wall_y = 8.0, oblique.wall_z0 = 1.5, oblique.wall_z1 = 5.5;
  oblique.facade_height = 6.0;
  oblique.views = 2;
  const LabelledCloud before = street(oblique, 37, false), after = street(oblique, 38, true);
  std::size_t hidden = 0;
  for (auto l : before.label) hidden += l == 2;
  ASSERT_GT(hidden, 1000u);
  HierarchicalOctreeComparator comparator;
  const auto summary = test::compare(comparator, before.cloud, after.cloud);
  ASSERT_EQ(summary.reference_sight.rfind("normals", 0), 0u) << summary.reference_sight;
  const double wall = flagged(comparator.targetChanged(), after, 1);
  const double covered = flagged(comparator.referenceChanged(), before, 2);
  const double rest = flagged(comparator.referenceChanged(), before, 0);
  std::cout << "wall flagged " << wall << ", hidden " << covered << ", rest " << rest << "\n";
  // Measured: 0.988, 0, 0; with the column's rules after the line of sight, 0.991, 0.285, 0.
  EXPECT_GE(wall, 0.9);
  EXPECT_LE(covered, 0.005);
  EXPECT_LE(rest, 0.005);
}
