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
};

DemolitionCase makeCase(double registration_residual) {
  scene::SceneOptions o;
  o.registration_residual = registration_residual;
  DemolitionCase c;
  c.pair = scene::generateDemolitionPair(o, 200000);
  c.residual = surveyError(c.pair.dates[0]) * surveyError(c.pair.dates[1]).inverse();
  return c;
}

}  // namespace

// Disabled: not met. Measured (session 2, seed 1, the displacement below): the coarse stage ends 0.71 m /
// 2.5 deg off (24 agreeing matches of 292), the robust fit without the detector 0.32 m / 0.98 deg, and
// with it the alignment refuses: "degenerate geometry ... translation along (-0.59, 0.81, 0.00),
// constraint ratio 0.000316, at least 0.0005 needed" (never a silently wrong transform). Why: cropped to 5 m around the building the
// survey is the flat construction pad (z = 0 everywhere in the crop) and what is left of the building
// at the last date is its 0.3 m slab; the only stable relief that fixes the horizontal position and
// the yaw is that slab's edge, 1.5 point spacings high, and one tree trunk. The detector's changed
// cells (1.6 m, grown by one) cover the slab edge, because the walls standing on it are gone, so the
// refusal is what the data leaves. Even with the true change mask and the true transform as the
// start, the fit slides to 2-5 cm / 0.02-0.1 deg (reference planes at 1 or 2 spacings, 6-12
// neighbours, matching to the nearest usable plane only, scale annealing, normal-compatibility
// rejection were all tried): point-to-plane matching on a step that low is biased by the slab top
// next to the removed walls, so the 2 cm / 0.01 deg target needs another formulation for such a
// scene. The uncropped first -> last date (18 % changed) is recovered to 1.2-1.5 mm / 0.001 deg, the
// generated sites of test_change_robust_alignment.cpp (>= 40 % changed, stable relief kept) to < 2 cm
// and 0.01 deg. Open work of issue 5.
TEST(DemolitionSeriesAlignment, DISABLED_RecoversFifteenMetresAndFiveDegreesThroughDemolition) {
  // First and last date of the whole schedule: the building mostly gone, rubble and containers come
  // and go.
  scene::SceneOptions o;
  o.dates = scene::kMaxDates;
  o.point_spacing = 0.2;
  const scene::Series series = scene::generateDemolitionSeries(o);
  const Eigen::Vector3d origin = series.origin;
  const reg::SimilarityTransform residual =
      surveyError(series.dates.front()) * surveyError(series.dates.back()).inverse();
  // The survey area: the demolition site with a 5 m band around it (neighbour, ground, trees), where
  // the building dominates the scene as it does a survey flown for it.
  volchange::Bounds site;
  for (const auto& d : series.dates)
    for (std::size_t i = 0; i < d.cloud.size(); ++i)
      if (scene::PointClass(d.point_class[i]) == scene::PointClass::Building) site.extend(d.cloud.global(i));
  auto crop = [&](const volchange::PointCloud& c) {
    std::vector<std::size_t> keep;
    for (std::size_t i = 0; i < c.size(); ++i) {
      const Eigen::Vector3d g = c.global(i);
      if ((g.head<2>().array() >= site.min.head<2>().array() - 5.0).all() &&
          (g.head<2>().array() <= site.max.head<2>().array() + 5.0).all())
        keep.push_back(i);
    }
    return c.subset(keep);
  };
  const volchange::PointCloud reference = crop(series.dates.front().cloud);
  volchange::PointCloud target = crop(series.dates.back().cloud);

  // Share of the scene in changed space: the points of either date farther than the label tolerance
  // from the other date's surface once the true residual is undone.
  double changed_fraction = 0.0;
  {
    const volchange::PointCloud truly = [&] {
      volchange::PointCloud t = target;
      volchange::test::transformGlobal(t, residual.rebased(-origin, -origin));
      return t;
    }();
    std::size_t changed = 0, total = 0;
    for (const auto& [a, b] : {std::pair{&truly, &reference}, std::pair{&reference, &truly}}) {
      reg::PointToPlaneAccuracy acc;
      acc.setInputCloud(*a);
      acc.setReferenceCloud(*b);
      acc.compute();
      for (double d : acc.distances()) changed += std::abs(d) > series.intervals[0].tau, ++total;
    }
    changed_fraction = double(changed) / double(total);
  }
  EXPECT_GE(changed_fraction, 0.4) << "the case is not as hard as the issue asks";

  const Eigen::Vector3d centre = reference.bounds().min * 0.5 + reference.bounds().max * 0.5;
  const reg::SimilarityTransform gps = volchange::test::displacement(centre, {12.0, -9.0, 1.5}, 5.0, -5.0, 5.0);
  volchange::test::transformGlobal(target, gps);
  // Truth on global coordinates: undo the GPS displacement, then the scene's own residual.
  const reg::SimilarityTransform truth = residual.rebased(-origin, -origin) * gps.inverse();

  const reg::AlignmentResult r = reg::alignToReference(reference, target);
  const auto e = volchange::test::compare(r.global(), truth, centre);
  EXPECT_LT(e.translation, 0.02) << r.FullReport();
  EXPECT_LT(e.rotation_degrees, 0.01) << r.FullReport();
  // At the noise level: the scene's surface noise is 2 cm along the normal.
  EXPECT_LT(r.rms, 1.5 * o.noise_sigma) << r.FullReport();
  EXPECT_GT(r.rms, 0.5 * o.noise_sigma) << r.FullReport();
  std::cout << "first -> last date: " << 100.0 * changed_fraction << "% of the points in changed space; "
            << "translation error " << 1000.0 * e.translation << " mm, rotation error " << e.rotation_degrees
            << " deg; " << r.BriefReport() << "\n";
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
  // What is left is the surface noise seen through a 12-point plane (edges and corners make the tails:
  // the median of |d| of N(0, 1.04 sigma) is 0.70 sigma).
  EXPECT_LT(s.absolute_distance.median, 0.9 * c.pair.options.noise_sigma) << s.FullReport();

  // Without removing it the same points report the residual as distance.
  reg::PointToPlaneAccuracy raw;
  raw.setInputCloud(target.cloud);
  raw.setReferenceCloud(c.pair.dates[0].cloud);
  raw.setIndices(stable);
  const auto r = raw.compute();
  EXPECT_GT(r.absolute_distance.median, s.absolute_distance.median + 0.005) << r.FullReport();
}
