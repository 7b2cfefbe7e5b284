// The detector on a real bi-temporal airborne LiDAR pair (../shared/data/autzen-bmx: 2010 and 2023 over
// a BMX track, most of the patch reshaped), cross-checked against CloudCompare's M3C2 at its 103 core
// points. M3C2 is no ground truth: this checks that the automatic tolerances survive a scene that
// mostly changed and that the labels agree with an independent method where it is confident.
#include <volchange/common/cloud_io.h>
#include <volchange/filters/hierarchical_octree_comparator.h>

#include "test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

using namespace volchange;

namespace {

struct CorePoint {
  Eigen::Vector3d position;
  bool significant = false;
};

/// CloudCompare's M3C2 export: a quoted CSV header, then X, Y, Z, ... with "significant change".
std::vector<CorePoint> readM3c2(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  for (std::stringstream header(line); std::getline(header, line, ',');) names.push_back(line);
  const auto column = std::find(names.begin(), names.end(), "\"significant change\"") - names.begin();
  EXPECT_LT(column, static_cast<std::ptrdiff_t>(names.size())) << path << ": no significant change column";
  std::vector<CorePoint> cores;
  while (std::getline(in, line)) {
    std::vector<double> v;
    for (std::stringstream row(line); std::getline(row, line, ',');) v.push_back(std::stod(line));
    if (static_cast<std::ptrdiff_t>(v.size()) <= column) continue;
    cores.push_back({{v[0], v[1], v[2]}, v[static_cast<std::size_t>(column)] != 0.0});
  }
  return cores;
}

/// The share of changed points among both dates' points within \p radius of a core point, horizontally
/// (M3C2's cylinders are near vertical on this terrain: normals' z 0.78-0.99).
double changedShareAround(const Eigen::Vector3d& core, double radius, const PointCloud& a, const std::vector<std::uint8_t>& la,
                   const PointCloud& b, const std::vector<std::uint8_t>& lb) {
  std::size_t near = 0, changed = 0;
  for (auto [cloud, labels] : {std::pair{&a, &la}, std::pair{&b, &lb}})
    for (std::size_t i = 0; i < cloud->size(); ++i) {
      const Eigen::Vector3d p = cloud->points[i].cast<double>() + cloud->shift;
      if ((p - core).head<2>().norm() > radius) continue;
      ++near;
      changed += (*labels)[i];
    }
  return near == 0 ? 0.0 : static_cast<double>(changed) / static_cast<double>(near);
}

}  // namespace

TEST(RealPair, AutzenAgreesWithM3c2AtTheCorePoints) {
  VOLCHANGE_REQUIRE_SHARED(dir, "autzen-bmx");
  const PointCloud reference = readCloud(dir + "/autzen-bmx-2010.las");
  const PointCloud target = readCloud(dir + "/autzen-bmx-2023.las");
  const std::vector<CorePoint> cores = readM3c2(dir + "/autzen-bmx-cc.txt");
  ASSERT_EQ(cores.size(), 103u);

  HierarchicalOctreeComparator comparator;
  comparator.setReferenceCloud(reference);
  comparator.setTargetCloud(target);
  const auto summary = comparator.compute();
  std::cout << summary.FullReport();

  // A core point is changed for the detector when most points around it are; within the surface
  // distance (3 spacings, ~25 points a date), about the footprint of CloudCompare's cylinders here
  // (12-17 points a date at 0.6 points / m^2).
  std::size_t agree = 0, m3c2_changed = 0, both_changed = 0, ours_changed = 0;
  double share_sum[2] = {0.0, 0.0};
  for (const CorePoint& c : cores) {
    const double share = changedShareAround(c.position, summary.surface_distance, reference,
                                            comparator.referenceChanged(), target, comparator.targetChanged());
    const bool ours = share > 0.5;
    agree += ours == c.significant;
    m3c2_changed += c.significant;
    ours_changed += ours;
    both_changed += ours && c.significant;
    share_sum[c.significant] += share;
  }
  const double share_changed = share_sum[1] / static_cast<double>(m3c2_changed);
  const double share_stable = share_sum[0] / static_cast<double>(cores.size() - m3c2_changed);
  std::cout << "core points: M3C2 " << m3c2_changed << " changed, ours " << ours_changed << ", both " << both_changed
            << ", agreement " << agree << " / " << cores.size() << "; changed share of the points around M3C2's "
            << "changed cores " << share_changed << ", around its unchanged ones " << share_stable << "\n";

  // Most of the patch changed: the cross-date plane spread (0.89 m) is 6.5 times the dates' own noise
  // (0.136 m), so the plane distance comes from the own noise (0.81 m) and the summary warns; taken from
  // the cross spread it was capped at the surface distance, 3.66 m, and nothing was found changed. Above
  // 1 m it would miss the median change itself.
  ASSERT_FALSE(summary.warnings.empty());
  EXPECT_LT(summary.plane_distance, 1.0);
  EXPECT_GT(summary.own_plane_median, 0.0);
  EXPECT_GT(summary.cross_plane_median, 3.0 * summary.own_plane_median);
  // Measured: 331 / 829 reference and 300 / 687 target points changed (were 0 / 0).
  EXPECT_GT(summary.reference_changed, reference.size() / 4);
  EXPECT_GT(summary.target_changed, target.size() / 4);
  // Measured at the cores: ours 27 changed, 23 of them M3C2's too (0.85); 23 of M3C2's 78 (0.29);
  // agreement 44 / 103, where flagging nothing agrees at M3C2's 25 unchanged (29, 27 and 50 before the
  // outlier, displacement and hole rules of issue 16 and the plane-spread floor of issue 21: a real-data
  // loss of 6 cores, 2 of them the outlier rule's (46 with it off), accepted for now against the scene
  // families' gains and recorded in the note). The detector is stricter
  // than M3C2 (a point-level test against a 0.81 m plane distance, where M3C2 averages a cylinder
  // against a 0.73-0.80 m detection level), so where it says changed M3C2 must mostly agree; the
  // margins allow two to four cores of change either way.
  EXPECT_GE(static_cast<double>(both_changed) / static_cast<double>(ours_changed), 0.85);
  EXPECT_GE(static_cast<double>(both_changed) / static_cast<double>(m3c2_changed), 0.28);
  EXPECT_GE(agree, 42u);
  // The labels follow M3C2's flag: measured shares 0.38 against 0.29 (0.42 against 0.27 before issue 16).
  EXPECT_GT(share_changed - share_stable, 0.08);
}
