// The acceptance case on the generated demolition series: the interval that removes two
// storeys and a wing, its second date displaced by up to 15 m and 5 degrees about all three axes.

#include "synthetic_site.h"

#include <volchange/registration/change_robust_alignment.h>
#include <volchange/registration/point_to_plane_accuracy.h>
#include <volchange/scene/demolition_scene.h>

#include <gtest/gtest.h>

namespace reg = volchange::registration;
namespace scene = volchange::scene;

namespace {

/// The scene's misregistration of a date as a map on site-frame coordinates (true -> surveyed).
reg::SimilarityTransform surveyError(const scene::SurveyDate& d) { return reg::SimilarityTransform::fromMatrix(d.registration_error); }

struct DemolitionCase {
  scene::Series pair;
  reg::SimilarityTransform residual;  ///< site frame: target as surveyed -> reference as surveyed
  double changed_fraction = 0.0;      ///< of both dates' points, in changed space
};

DemolitionCase makeCase(double registration_residual) {
  scene::SceneOptions o;
  o.registration_residual = registration_residual;
  DemolitionCase c;
  c.pair = scene::generateDemolitionPair(o, 200000);
  c.residual = surveyError(c.pair.dates[0]) * surveyError(c.pair.dates[1]).inverse();
  std::size_t changed = 0, total = 0;
  for (const auto* v : {&c.pair.intervals[0].reference_changed, &c.pair.intervals[0].target_changed})
    for (auto x : *v) changed += x, ++total;
  c.changed_fraction = double(changed) / double(total);
  return c;
}

}  // namespace

TEST(DemolitionSeriesAlignment, RecoversFifteenMetresAndFiveDegreesThroughDemolition) {
  DemolitionCase c = makeCase(0.03);
  const volchange::PointCloud& reference = c.pair.dates[0].cloud;
  volchange::PointCloud target = c.pair.dates[1].cloud;
  const Eigen::Vector3d origin = c.pair.origin;
  const Eigen::Vector3d centre = reference.bounds().min * 0.5 + reference.bounds().max * 0.5;
  const reg::SimilarityTransform gps = volchange::test::displacement(centre, {12.0, -9.0, 1.5}, 5.0, -5.0, 5.0);
  volchange::test::transformGlobal(target, gps);
  // Truth on global coordinates: undo the GPS displacement, then the scene's own residual.
  const reg::SimilarityTransform truth = c.residual.rebased(-origin, -origin) * gps.inverse();

  const reg::AlignmentResult r = reg::alignToReference(reference, target);
  const auto e = volchange::test::compare(r.global(), truth, centre);
  RecordProperty("changed_fraction", std::to_string(c.changed_fraction));
  EXPECT_LT(e.translation, 0.02) << r.FullReport() << "changed " << c.changed_fraction;
  EXPECT_LT(e.rotation_degrees, 0.01) << r.FullReport();
  // At the noise level: the scene's surface noise is 2 cm along the normal.
  EXPECT_LT(r.rms, 1.5 * c.pair.options.noise_sigma) << r.FullReport();
  EXPECT_GT(r.rms, 0.5 * c.pair.options.noise_sigma) << r.FullReport();
  std::cout << "demolition interval: " << 100.0 * c.changed_fraction << "% of the points changed; translation error "
            << 1000.0 * e.translation << " mm, rotation error " << e.rotation_degrees << " deg; " << r.BriefReport()
            << "\n";
}

TEST(DemolitionSeriesAlignment, AccuracyReproducesTheInjectedRegistrationResidual) {
  DemolitionCase c = makeCase(0.05);
  const auto& truth = c.pair.intervals[0];
  const auto& target = c.pair.dates[1];
  std::vector<std::size_t> stable;
  for (std::size_t i = 0; i < target.cloud.size(); ++i) {
    const auto k = scene::PointClass(target.point_class[i]);
    if (!truth.target_changed[i] && (k == scene::PointClass::Ground || k == scene::PointClass::NeighbourBuilding ||
                                     k == scene::PointClass::Building))
      stable.push_back(i);
  }
  reg::PointToPlaneAccuracy acc;
  acc.options().remove_offset = true;
  acc.setInputCloud(target.cloud);
  acc.setReferenceCloud(c.pair.dates[0].cloud);
  acc.setIndices(stable);
  const auto s = acc.compute();
  // The removed offset is the injected residual (target -> reference), compared where the points are.
  const Eigen::Vector3d centre = target.cloud.bounds().min * 0.5 + target.cloud.bounds().max * 0.5 - c.pair.origin;
  const double injected = (c.residual(centre) - centre).norm();
  ASSERT_GT(injected, 0.01) << "the scene injected no residual to reproduce";
  EXPECT_LT((s.offset(centre) - c.residual(centre)).norm(), 0.005)
      << s.FullReport() << "injected " << (c.residual(centre) - centre).transpose();
  EXPECT_LT(volchange::test::compare(s.offset, c.residual, centre).rotation_degrees, 0.01);
  // What is left is the surface noise of two dates seen through a 12-point plane.
  EXPECT_LT(s.signed_distance.rms, 1.5 * c.pair.options.noise_sigma) << s.FullReport();

  // Without removing it the same points report the residual as distance.
  reg::PointToPlaneAccuracy raw;
  raw.setInputCloud(target.cloud);
  raw.setReferenceCloud(c.pair.dates[0].cloud);
  raw.setIndices(stable);
  const auto r = raw.compute();
  EXPECT_GT(r.signed_distance.rms, s.signed_distance.rms + 0.005) << r.FullReport();
}
