// The volume stage at a coarse leaf on a car park whose cars all moved one bay over: every cell of the
// leaf's size holds part of a car that went and part of one that came, and the analytic volumes are the
// boxes'. Fed the voxels of the truly changed points (no detector).

#include "synthetic_site.h"

#include <volchange/filters/changed_point_voxels.h>

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

namespace volchange {
namespace {

using Volume = VolumeFromChangedVoxels;

struct Yard {
  test::SitePair pair;
  double removed = 0.0, added = 0.0;  // analytic, m3
};

/// Ten bays 2.6 m apart along x; cars (1.8 x 4.5 x 1.4 m) in the even bays on the first date, in the odd
/// ones on the second. Points every 0.2 m, 2 cm noise; the voxels of the changed points at \p leaf.
Yard movedCars(double leaf) {
  Yard y;
  test::SiteSampler s(0.2, 0.02, 7);
  const double width = 1.8, length = 4.5, height = 1.4;
  const auto car = [&](int bay) {
    const Eigen::Vector2d centre(3.13 + 2.6 * bay, 10.37);
    return std::pair<Eigen::Vector2d, Eigen::Vector2d>{centre - Eigen::Vector2d(width, length) / 2,
                                                       centre + Eigen::Vector2d(width, length) / 2};
  };
  const auto under = [&](int parity, double x, double yy) {
    for (int bay = parity; bay < 10; bay += 2) {
      const auto [lo, hi] = car(bay);
      if (x >= lo.x() && x <= hi.x() && yy >= lo.y() && yy <= hi.y()) return true;
    }
    return false;
  };
  const Eigen::Vector2d site_min(0, 0), site_max(30, 20);
  PointCloud* dates[2] = {&y.pair.reference, &y.pair.target};
  for (int d = 0; d < 2; ++d) {
    // Each date's ground where it has no car: changed where the other date had one.
    s.horizontal(*dates[d], site_min, site_max, 0.0, false, [&](double x, double yy) { return !under(0, x, yy) && !under(1, x, yy); });
    s.horizontal(*dates[d], site_min, site_max, 0.0, true, [&](double x, double yy) { return under(1 - d, x, yy); });
    for (int bay = d; bay < 10; bay += 2) s.box(*dates[d], car(bay).first, car(bay).second, 0.0, height, true);
  }
  y.removed = y.added = 5 * width * length * height;
  y.pair.voxels = voxelsOfChangedPoints(y.pair.reference, s.changedOf(y.pair.reference), y.pair.target,
                                        s.changedOf(y.pair.target), leaf);
  return y;
}

/// The volumes of \p y's pair with the points' noise known, as comparePair passes the detector's (every
/// cell here is an edge cell, whose spread is no measure of the noise).
Volume::Summary measure(const Yard& y, const Volume::Options& options) {
  Volume volume;
  volume.setOptions(options);
  volume.setReferenceCloud(y.pair.reference);
  volume.setTargetCloud(y.pair.target);
  volume.setChangedVoxels(y.pair.voxels);
  Volume::MeasuredErrors errors;
  errors.point_noise_m = 0.02;
  volume.setMeasuredErrors(errors);
  return volume.compute();
}

TEST(CoarseLeafVolumes, CarsMovedOneBayKeepBothVolumesAtALeafWiderThanTheGaps) {
  const double leaf = 1.9;  // the yard family's automatic leaf on some seeds: wider than a bay's gap
  const Yard y = movedCars(leaf);
  Volume::Options options;
  options.grid_size = leaf;
  const Volume::Summary v = measure(y, options);
  std::cout << v.FullReport();
  EXPECT_NEAR(v.removed_m3, y.removed, 0.02 * y.removed);
  EXPECT_NEAR(v.added_m3, y.added, 0.02 * y.added);
  EXPECT_TRUE(v.removed_interval.contains(y.removed)) << v.BriefReport();
  EXPECT_TRUE(v.added_interval.contains(y.added)) << v.BriefReport();
  // One height per cell (blocks as large as the cell: more points per block than a cell holds) nets
  // the car that went against the one that came: the scene does exercise the bias.
  options.min_points_per_cell = 100000;
  const Volume::Summary whole = measure(y, options);
  EXPECT_LT(whole.removed_m3, 0.95 * y.removed) << whole.BriefReport();
  EXPECT_LT(whole.added_m3, 0.95 * y.added) << whole.BriefReport();
}

}  // namespace
}  // namespace volchange
