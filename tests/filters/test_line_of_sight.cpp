// The free-space evidence along each point's line of sight (Options::line_of_sight): a street-level survey
// of a facade, where the vertical is not the line of sight. A wall built in front of the facade hides part
// of it (and of the ground) from the second date's cameras: the wall is change (added), the surfaces it
// hides are missing data, not removal. The clouds carry normals facing the cameras, as volchange densify
// writes them.

#include <volchange/filters/hierarchical_octree_comparator.h>

#include "synthetic_site.h"

#include <gtest/gtest.h>

#include <array>

using namespace volchange;
using volchange::test::LabelledCloud;
using volchange::test::SurfaceSampler;

namespace {

// Cameras along the street, 13 m from the facade (y = 10), at eye height.
const std::array<Eigen::Vector3d, 3> kCameras = {Eigen::Vector3d(4, -3, 1.5), Eigen::Vector3d(10, -3, 1.5),
                                                 Eigen::Vector3d(16, -3, 1.5)};
// The wall built in the second date: x in [7, 13], z in [0, 4], at y = 3.
constexpr double kWallY = 3.0;

bool behindWall(const Eigen::Vector3d& camera, const Eigen::Vector3d& x) {
  if (x.y() <= kWallY + 0.05) return false;
  const double t = (kWallY - camera.y()) / (x.y() - camera.y());
  const Eigen::Vector3d at = camera + t * (x - camera);
  return at.x() >= 7.0 && at.x() <= 13.0 && at.z() >= 0.0 && at.z() <= 4.0;
}
bool hiddenFromAll(const Eigen::Vector3d& x) {
  for (const auto& c : kCameras)
    if (!behindWall(c, x)) return false;
  return true;
}

/// The facade (y = 10, x in [0, 20], z in [0, 10]) and the street's ground (y in [-3, 10]), with normals
/// facing the cameras; the wall too when \p with_wall, and then without what it hides from every camera.
/// The wall's points are labelled 1; without the wall, the points it hides are labelled 2, those under its
/// footprint 3.
LabelledCloud street(std::uint32_t seed, bool with_wall) {
  SurfaceSampler s(seed, test::kSiteSpacing, test::kSiteNoise);
  LabelledCloud out;
  const test::Mask hidden = [&](const Eigen::Vector3d& p) { return with_wall && hiddenFromAll(p); };
  s.rectangle(out, {0, 10, 0}, {20, 0, 0}, {0, 0, 10}, 0, hidden);
  const std::size_t facade = out.cloud.size();
  s.rectangle(out, {0, -3, 0}, {20, 0, 0}, {0, 13, 0}, 0, hidden);
  const std::size_t ground = out.cloud.size();
  if (with_wall) {
    s.rectangle(out, {7, kWallY, 0}, {6, 0, 0}, {0, 0, 4}, 1);
    s.rectangle(out, {7, kWallY + 0.3, 4}, {6, 0, 0}, {0, -0.3, 0}, 1);  // its top, 0.3 m thick
  }
  // The ground under the wall's footprint (and a spacing about it) is where the wall stands, not hidden.
  const auto underWall = [](const Eigen::Vector3d& p) {
    return p.x() > 7.0 - test::kSiteSpacing && p.x() < 13.0 + test::kSiteSpacing && p.y() < kWallY + 0.3 + test::kSiteSpacing;
  };
  for (std::size_t i = 0; i < out.cloud.size(); ++i) {
    const Eigen::Vector3d p = out.cloud.points[i].cast<double>();
    if (!with_wall && out.label[i] == 0 && hiddenFromAll(p)) out.label[i] = underWall(p) ? 3 : 2;
  }
  auto& nx = out.cloud.addField("nx", FieldType::Float32);
  auto& ny = out.cloud.addField("ny", FieldType::Float32);
  auto& nz = out.cloud.addField("nz", FieldType::Float32);
  for (std::size_t i = 0; i < out.cloud.size(); ++i) {
    const bool level = (i >= facade && i < ground) || (out.label[i] == 1 && out.cloud.points[i].z() > 3.95f);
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
  const LabelledCloud before = street(31, false), after = street(32, true);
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
    if (sight == Sight::Automatic) {  // measured: 0.968, 0.013, 0.0002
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
  const LabelledCloud before = street(33, true), after = street(34, false);
  HierarchicalOctreeComparator comparator;
  test::compare(comparator, before.cloud, after.cloud);
  const double wall = flagged(comparator.referenceChanged(), before, 1);
  const double revealed = flagged(comparator.targetChanged(), after, 2);
  const double rest = flagged(comparator.targetChanged(), after, 0);
  std::cout << "wall flagged " << wall << ", revealed " << revealed << ", rest " << rest << "\n";
  EXPECT_GE(wall, 0.9);  // measured: 0.964, 0.009, 0.0002
  EXPECT_LE(revealed, 0.02);  // the revealed ground, as above; none of the facade
  EXPECT_LE(flaggedOn(comparator.targetChanged(), after, 2, /*facade=*/true), 0.0);
  EXPECT_LE(rest, 0.005);
}

TEST(LineOfSight, NormalsNotOrientedLeaveTheVertical) {
  // Normals of either sign (fitted without a viewpoint) say nothing of the sensor.
  LabelledCloud before = street(35, false);
  const LabelledCloud after = street(36, true);
  ScalarField* ny = before.cloud.field("ny");
  ScalarField* nz = before.cloud.field("nz");
  for (std::size_t i = 0; i < before.cloud.size(); i += 2) ny->values[i] = -ny->values[i], nz->values[i] = -nz->values[i];
  HierarchicalOctreeComparator comparator;
  const auto summary = test::compare(comparator, before.cloud, after.cloud);
  EXPECT_EQ(summary.reference_sight.rfind("vertical", 0), 0u) << summary.reference_sight;
  EXPECT_EQ(summary.target_sight.rfind("normals", 0), 0u) << summary.target_sight;
}
