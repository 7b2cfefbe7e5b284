// Each stage on its own, in one local frame: the global stage from metres and degrees away, the robust
// fine stage from its start, and the refusals.

#include "synthetic_site.h"

#include <volchange/common/error.h>
#include <volchange/registration/coarse_alignment.h>
#include <volchange/registration/robust_point_to_plane_icp.h>

#include <gtest/gtest.h>

namespace reg = volchange::registration;
using volchange::test::compare;
using volchange::test::displacement;
using volchange::test::makeSite;
using volchange::test::SiteOptions;

namespace {

std::vector<Eigen::Vector3f> moved(const std::vector<Eigen::Vector3f>& p, const reg::SimilarityTransform& t) {
  std::vector<Eigen::Vector3f> out;
  for (const auto& x : p) out.push_back(t(x.cast<double>()).cast<float>());
  return out;
}

struct Pair {
  std::vector<Eigen::Vector3f> reference, target;
  reg::SimilarityTransform truth;  // target -> reference
  double changed_fraction = 0.0;   // of the target's points
};

Pair demolitionPair(const Eigen::Vector3d& offset, double roll, double pitch, double yaw) {
  SiteOptions before, after;
  after.demolished = true;
  const auto a = makeSite(before);
  const auto b = makeSite(after);
  const reg::SimilarityTransform off = displacement(Eigen::Vector3d::Zero(), offset, roll, pitch, yaw);
  Pair p;
  p.reference = a.cloud.points;
  p.target = moved(b.cloud.points, off);
  p.truth = off.inverse();
  std::size_t changed = 0;
  for (auto c : b.changed) changed += c;
  p.changed_fraction = double(changed) / double(b.changed.size());
  return p;
}

}  // namespace

TEST(SyntheticSite, DemolitionChangesMoreThanFortyPercent) {
  const Pair p = demolitionPair(Eigen::Vector3d::Zero(), 0, 0, 0);
  SiteOptions before;
  const auto a = makeSite(before);
  std::size_t changed = 0;
  for (auto c : a.changed) changed += c;
  // The test scene must be as hard as the issue asks: >= 40 % of the scene in changed space.
  EXPECT_GE(double(changed) / double(a.changed.size()), 0.40);
  EXPECT_GT(p.changed_fraction, 0.10);
}

TEST(CoarseAlignment, RecoversFifteenMetresAndFiveDegreesToAboutAVoxel) {
  const Pair p = demolitionPair({12.0, -9.0, 1.5}, 3.0, -2.0, 5.0);
  reg::CoarseAlignment coarse;
  const auto r = coarse.compute(p.reference, p.target);
  // Within the fine stage's reach: every point of the site lands within two working voxels.
  double worst = 0.0;
  for (const auto& x : p.target) worst = std::max(worst, (r.transform(x.cast<double>()) - p.truth(x.cast<double>())).norm());
  EXPECT_LT(worst, 2.0 * r.summary.voxel) << r.summary.FullReport();
  EXPECT_GT(r.summary.overlap, 0.3);
}

TEST(CoarseAlignment, IsDeterministic) {
  const Pair p = demolitionPair({-14.0, 5.0, -1.0}, -2.0, 1.0, -4.0);
  reg::CoarseAlignment coarse;
  const auto a = coarse.compute(p.reference, p.target);
  const auto b = coarse.compute(p.reference, p.target);
  EXPECT_EQ(a.transform.matrix(), b.transform.matrix());
  EXPECT_EQ(a.summary.iterations, b.summary.iterations);
}

TEST(CoarseAlignment, RefusesCloudsThatDoNotOverlap) {
  const Pair p = demolitionPair({0, 0, 0}, 0, 0, 0);
  const auto far = moved(p.target, displacement(Eigen::Vector3d::Zero(), {400.0, 0.0, 0.0}, 0, 0, 0));
  reg::CoarseAlignment coarse;
  coarse.options().max_offset = 20.0;
  try {
    coarse.compute(p.reference, far);
    FAIL() << "no error for clouds 400 m apart with a 20 m search";
  } catch (const volchange::Error& e) {
    EXPECT_NE(std::string(e.what()).find("do not overlap"), std::string::npos) << e.what();
  }
}

TEST(RobustPointToPlaneIcp, ConvergesThroughChangeFromACoarseStart) {
  const Pair p = demolitionPair({0.4, -0.3, 0.2}, 0.4, -0.3, 0.6);
  reg::RobustPointToPlaneIcp icp;
  icp.options().initial_max_distance = 1.5;
  icp.setReference(p.reference);
  const auto r = icp.align(p.target, reg::SimilarityTransform{});
  const auto e = compare(r.transform, p.truth, Eigen::Vector3d::Zero());
  EXPECT_LT(e.translation, 0.02) << r.summary.FullReport();
  EXPECT_LT(e.rotation_degrees, 0.01) << r.summary.FullReport();
  EXPECT_TRUE(r.summary.converged);
  // Noise is 2 cm on both dates; the reference planes average theirs away.
  EXPECT_LT(r.summary.rms, 0.03);
  EXPECT_GT(r.summary.rms, 0.012);
}

TEST(RobustPointToPlaneIcp, HonoursTheExclusionPredicate) {
  const Pair p = demolitionPair({0.1, 0.1, 0.0}, 0, 0, 0.2);
  reg::RobustPointToPlaneIcp icp;
  icp.setReference(p.reference);
  // Everything west of x = 0 excluded: what remains must still give the truth, and the count shows.
  const auto r = icp.align(p.target, reg::SimilarityTransform{}, [](const Eigen::Vector3d& x) { return x.x() < 0.0; });
  EXPECT_GT(r.summary.excluded, r.summary.samples / 4);
  EXPECT_LT(compare(r.transform, p.truth, Eigen::Vector3d::Zero()).translation, 0.02);
}

TEST(RobustPointToPlaneIcp, RefusesAPlanarScene) {
  SiteOptions flat;
  flat.buildings = false;
  flat.undulation = 0.0;
  const auto a = makeSite(flat);
  flat.seed = 99;
  const auto b = makeSite(flat);
  reg::RobustPointToPlaneIcp icp;
  icp.options().max_iterations = 5;  // the refusal comes after the fit, whatever its length
  icp.setReference(a.cloud.points);
  // Sliding along the plane is free: only the noise of the normals constrains it.
  EXPECT_LT(icp.referenceConstraintRatio(), icp.options().min_constraint_ratio);
  EXPECT_THROW(icp.align(b.cloud.points, reg::SimilarityTransform{}), volchange::Error);
}

// The refusal must not hang on the noise level: a flat site scores at least ten times under the
// threshold at 2 and 5 cm of noise (measured 3e-6 and 1.3e-5; on 12-point planes at the reference
// voxel, the measure before, 3.4e-4 and 2.2e-3: the 5 cm plane passed), a demolished site with its
// walls gone at least a hundred times over it (measured 0.057).
TEST(RobustPointToPlaneIcp, PlanarRefusalHasAClearMarginWhateverTheNoise) {
  reg::RobustPointToPlaneIcp icp;
  const double threshold = icp.options().min_constraint_ratio;
  for (double noise : {0.02, 0.05}) {
    SiteOptions flat;
    flat.buildings = false;
    flat.undulation = 0.0;
    flat.noise = noise;
    icp.setReference(makeSite(flat).cloud.points);
    EXPECT_LT(icp.referenceConstraintRatio(), 0.1 * threshold) << "noise " << noise;
  }
  SiteOptions demolished;
  demolished.demolished = true;
  icp.setReference(makeSite(demolished).cloud.points);
  EXPECT_GT(icp.referenceConstraintRatio(), 100.0 * threshold);
}
