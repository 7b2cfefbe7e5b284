// The issue's acceptance case on the generated demolition series: the interval that removes two
// storeys and a wing, its second date displaced by up to 15 m and 5 degrees about all three axes.

#include "synthetic_site.h"

#include <volchange/registration/change_robust_alignment.h>
#include <volchange/registration/point_to_plane_accuracy.h>
#include <volchange/scene/demolition_scene.h>

#include <volchange/common/error.h>

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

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

/// First and last date of the whole schedule (the building mostly gone, rubble and containers come and
/// go), cropped as a survey flown for the building would be, the last date displaced as consumer GPS
/// leaves it: 15 m and 5 degrees about all three axes.
class DemolitionFirstToLast : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene::SceneOptions o;
    o.dates = scene::kMaxDates;
    o.point_spacing = 0.2;
    series_ = std::make_unique<scene::Series>(scene::generateDemolitionSeries(o));
  }
  static void TearDownTestSuite() { series_.reset(); }

  /// Both dates cropped to \p band metres around the footprints of the points of these classes.
  void crop(const std::vector<scene::PointClass>& around, double band) {
    std::vector<volchange::Bounds> boxes(around.size());
    for (const auto& d : series_->dates)
      for (std::size_t i = 0; i < d.cloud.size(); ++i)
        for (std::size_t b = 0; b < around.size(); ++b)
          if (scene::PointClass(d.point_class[i]) == around[b]) boxes[b].extend(d.cloud.global(i));
    auto inside = [&](const volchange::PointCloud& c) {
      std::vector<std::size_t> keep;
      for (std::size_t i = 0; i < c.size(); ++i) {
        const Eigen::Vector3d g = c.global(i);
        for (const auto& box : boxes)
          if ((g.head<2>().array() >= box.min.head<2>().array() - band).all() &&
              (g.head<2>().array() <= box.max.head<2>().array() + band).all()) {
            keep.push_back(i);
            break;
          }
      }
      return c.subset(keep);
    };
    reference_ = inside(series_->dates.front().cloud);
    target_ = inside(series_->dates.back().cloud);
  }

  /// Share of the scene in changed space: the points of either date farther than the label tolerance
  /// from the other date's surface once the true residual is undone.
  double changedFraction() const {
    const volchange::PointCloud truly_moved = [&] {
      volchange::PointCloud t = target_;
      volchange::test::transformGlobal(t, residual().rebased(-series_->origin, -series_->origin));
      return t;
    }();
    const volchange::PointCloud* truly = &truly_moved;
    const volchange::PointCloud* reference = &reference_;
    std::size_t changed = 0, total = 0;
    for (const auto& [a, b] : {std::pair{truly, reference}, std::pair{reference, truly}}) {
      reg::PointToPlaneAccuracy acc;
      acc.setInputCloud(*a);
      acc.setReferenceCloud(*b);
      acc.compute();
      for (double d : acc.distances()) changed += std::abs(d) > series_->intervals[0].tau, ++total;
    }
    return double(changed) / double(total);
  }

  /// The target displaced by GPS; returns the truth (global coordinates): the GPS displacement undone,
  /// then the scene's own residual.
  reg::SimilarityTransform displaceTarget() {
    const Eigen::Vector3d centre = this->centre();
    const reg::SimilarityTransform gps = volchange::test::displacement(centre, {12.0, -9.0, 1.5}, 5.0, -5.0, 5.0);
    volchange::test::transformGlobal(target_, gps);
    return residual().rebased(-series_->origin, -series_->origin) * gps.inverse();
  }

  /// Aligns the displaced target and checks the issue's targets (2 cm, 0.01 deg, RMS at the noise) and
  /// the precision the fit reports for itself: every motion pinned well under the target, and no more
  /// optimistic than the Cramer-Rao bound on the exact normals (yaw 0.003 deg, x and y 0.9 mm).
  void expectIssueTargets(const char* what, double changed) {
    const reg::SimilarityTransform truth = displaceTarget();
    const reg::AlignmentResult r = reg::alignToReference(reference_, target_);
    const auto e = volchange::test::compare(r.global(), truth, centre());
    EXPECT_LT(e.translation, 0.02) << r.FullReport();
    EXPECT_LT(e.rotation_degrees, 0.01) << r.FullReport();
    // At the noise level: the scene's surface noise is 2 cm along the normal.
    const double noise = series_->options.noise_sigma;
    EXPECT_LT(r.rms, 1.5 * noise) << r.FullReport();
    EXPECT_GT(r.rms, 0.5 * noise) << r.FullReport();
    const auto& predicted = r.fine.back().predicted_deviation;
    EXPECT_LT(predicted(2), 0.01) << r.FullReport();
    EXPECT_GT(predicted(2), 0.002) << r.FullReport();
    EXPECT_LT(predicted.tail<3>().maxCoeff(), 0.02) << r.FullReport();
    EXPECT_GT(predicted.head<2>().minCoeff(), 0.0) << r.FullReport();
    std::cout << "first -> last date, " << what << ": " << 100.0 * changed << "% changed; translation error "
              << 1000.0 * e.translation << " mm, rotation error " << e.rotation_degrees << " deg (predicted sd: yaw "
              << predicted(2) << " deg, x " << 1000.0 * predicted(3) << " mm); " << r.BriefReport() << "\n";
  }

  Eigen::Vector3d centre() const { return reference_.bounds().min * 0.5 + reference_.bounds().max * 0.5; }
  static reg::SimilarityTransform residual() {
    return surveyError(series_->dates.front()) * surveyError(series_->dates.back()).inverse();
  }

  static std::unique_ptr<scene::Series> series_;  // generated once: a few seconds
  volchange::PointCloud reference_, target_;
};
std::unique_ptr<scene::Series> DemolitionFirstToLast::series_;

// Cropped to 5 m around the building (57 % changed) the stable relief that fixes x, y and the yaw is
// the 0.3 m slab's edge (1.5 point spacings high) and one trunk. With the true stable points and the
// scene's exact normals the Cramer-Rao bound at its 2 cm noise (both dates noisy) is x, y 2.4 / 2.0 mm
// but yaw 0.012 / 0.010 deg (seeds 1 / 2; bench_alignment_determinacy): no estimator meets the issue's
// 0.01 deg there, and the fine fit, blind to a step that low (its planes smear it), slides 5-6 cm /
// 0.1-0.4 deg even from the truth. Refusing, with the weak motions named, is the right answer.
TEST_F(DemolitionFirstToLast, RefusesTheBuildingCropWhereOnlyTheSlabEdgeFixesTheYaw) {
  crop({scene::PointClass::Building}, 5.0);
  const double changed = changedFraction();
  EXPECT_GE(changed, 0.5);
  displaceTarget();
  try {
    const reg::AlignmentResult r = reg::alignToReference(reference_, target_);
    ADD_FAILURE() << "aligned an undetermined scene: " << r.FullReport();
  } catch (const volchange::Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("degenerate"), std::string::npos) << m;
    EXPECT_NE(m.find("standard deviations of x"), std::string::npos) << m;
    EXPECT_NE(m.find("yaw"), std::string::npos) << m;
    std::cout << "5 m around the building, " << 100.0 * changed << "% changed: " << m << "\n";
  }
}

// The same dates with the neighbour building kept (2 m around both footprints): 54 % changed, and the
// bound is x, y 0.9 mm, yaw 0.003 deg (seeds 1-3). Measured (bench_alignment_determinacy --align SEED
// 2n) 0.0052 / 0.0063 / 0.0066 deg (seeds 1 / 2 / 3), translation 2.4 / 1.7 / 1.3 mm.
TEST_F(DemolitionFirstToLast, RecoversFifteenMetresAndFiveDegreesWithTheNeighbourKept) {
  crop({scene::PointClass::Building, scene::PointClass::NeighbourBuilding}, 2.0);
  const double changed = changedFraction();
  EXPECT_GE(changed, 0.4) << "the case is not as hard as the issue asks";
  expectIssueTargets("neighbour kept", changed);
}

// 5 m around both footprints: 40 % changed, trees and a car in, more stable ground beside the changes.
// Measured (--align SEED 5n) 0.0065 / 0.0018 / 0.0054 deg (seeds 1 / 2 / 3), translation 3.1 / 1.7 /
// 1.1 mm; with the changed cells grown by a margin (before) 0.012 / 0.010 / 0.011 deg.
TEST_F(DemolitionFirstToLast, RecoversFifteenMetresAndFiveDegreesWithFiveMetresAround) {
  crop({scene::PointClass::Building, scene::PointClass::NeighbourBuilding}, 5.0);
  const double changed = changedFraction();
  EXPECT_GE(changed, 0.4) << "the case is not as hard as the issue asks";
  expectIssueTargets("5 m around both buildings", changed);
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
