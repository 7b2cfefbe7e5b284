#pragma once
// The scene of issue 21, as a new PCL user builds it: a 40 x 40 m ground grid at 0.2 m in both dates, and in
// the reference only a 4 x 4 x 3 m box standing on it (roof and walls at the same spacing; the ground under
// it unseen). Exact truth: the box's 48 m^3 removed, the target's 19 x 19 ground points inside the box's
// footprint revealed.

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>

namespace volchange::test {

struct BoxScene {
  static constexpr double kSpacing = 0.2, kExtent = 40.0;
  static constexpr double kBoxLo = 18.0, kBoxHi = 22.0, kBoxHeight = 3.0;
  static constexpr double kVolume = (kBoxHi - kBoxLo) * (kBoxHi - kBoxLo) * kBoxHeight;  // 48 m^3

  /// Strictly inside the box's footprint (the ground the box hid), with a tolerance for float grids.
  static bool underBox(double x, double y) {
    const double e = 1e-3;
    return x > kBoxLo + e && x < kBoxHi - e && y > kBoxLo + e && y < kBoxHi - e;
  }

  /// Points of the ground grid (i, j) * spacing, without those under the box when \p hide_under_box.
  template <typename PointT>
  static void addGround(pcl::PointCloud<PointT>& cloud, bool hide_under_box) {
    const int n = static_cast<int>(std::lround(kExtent / kSpacing));
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j) {
        const double x = i * kSpacing, y = j * kSpacing;
        if (hide_under_box && underBox(x, y)) continue;
        cloud.push_back(point<PointT>(x, y, 0.0));
      }
  }

  /// The box's roof and its four walls (the walls' foot row is the ground's, so it starts one row up).
  template <typename PointT>
  static void addBox(pcl::PointCloud<PointT>& cloud) {
    const int n = static_cast<int>(std::lround((kBoxHi - kBoxLo) / kSpacing));
    const int h = static_cast<int>(std::lround(kBoxHeight / kSpacing));
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j) cloud.push_back(point<PointT>(kBoxLo + i * kSpacing, kBoxLo + j * kSpacing, kBoxHeight));
    for (int k = 1; k < h; ++k)
      for (int i = 0; i <= n; ++i) {
        const double u = kBoxLo + i * kSpacing, z = k * kSpacing;
        cloud.push_back(point<PointT>(u, kBoxLo, z));
        cloud.push_back(point<PointT>(u, kBoxHi, z));
        if (i == 0 || i == n) continue;  // the corners are on the first two walls
        cloud.push_back(point<PointT>(kBoxLo, u, z));
        cloud.push_back(point<PointT>(kBoxHi, u, z));
      }
  }

  template <typename PointT>
  static typename pcl::PointCloud<PointT>::Ptr reference() {
    auto c = pcl::make_shared<pcl::PointCloud<PointT>>();
    addGround(*c, true);
    addBox(*c);
    return c;
  }
  template <typename PointT>
  static typename pcl::PointCloud<PointT>::Ptr target() {
    auto c = pcl::make_shared<pcl::PointCloud<PointT>>();
    addGround(*c, false);
    return c;
  }

  template <typename PointT>
  static PointT point(double x, double y, double z) {
    PointT p;
    p.x = static_cast<float>(x);
    p.y = static_cast<float>(y);
    p.z = static_cast<float>(z);
    return p;
  }
};

}  // namespace volchange::test
