#include <volchange/common/error.h>
#include <volchange/filters/changed_point_voxels.h>

#include <gtest/gtest.h>

using namespace volchange;

namespace {

PointCloud cloudAt(const Eigen::Vector3d& shift, std::initializer_list<Eigen::Vector3d> global_points) {
  PointCloud cloud;
  cloud.shift = shift;
  for (const auto& g : global_points) cloud.points.push_back((g - shift).cast<float>());
  return cloud;
}

}  // namespace

TEST(ChangedPointVoxels, VoxelsHoldTheFlaggedPointsOfBothDatesInTheReferenceShift) {
  // UTM-sized coordinates, the target in another shift: voxels are in the reference's local frame.
  const Eigen::Vector3d shift(512000, 5403000, 100), other_shift(512100, 5403050, 90);
  const PointCloud reference = cloudAt(shift, {shift + Eigen::Vector3d(0.25, 0.25, 0.25), shift + Eigen::Vector3d(0.3, 0.1, 0.4),
                                               shift + Eigen::Vector3d(5.2, 0.1, 0.1)});
  const PointCloud target = cloudAt(other_shift, {shift + Eigen::Vector3d(0.1, 0.2, 0.3), shift + Eigen::Vector3d(2.6, 1.4, 0.2)});
  const ChangedVoxels voxels = voxelsOfChangedPoints(reference, {1, 1, 0}, target, {1, 1}, 0.5);
  ASSERT_EQ(voxels.size(), 2u);  // (0,0,0): two removed, one added; (5,2,0): one added; the unflagged point: none
  EXPECT_TRUE(voxels[0].center.isApprox(Eigen::Vector3d(0.25, 0.25, 0.25), 1e-4)) << voxels[0].center.transpose();
  EXPECT_DOUBLE_EQ(voxels[0].size, 0.5);
  EXPECT_EQ(voxels[0].sign, -1);
  EXPECT_DOUBLE_EQ(voxels[0].score, 1.0);
  EXPECT_TRUE(voxels[1].center.isApprox(Eigen::Vector3d(2.75, 1.25, 0.25), 1e-4)) << voxels[1].center.transpose();
  EXPECT_EQ(voxels[1].sign, 1);
}

TEST(ChangedPointVoxels, RefusesFlagsThatDoNotMatchTheirCloudAndABadLeaf) {
  const PointCloud a = cloudAt(Eigen::Vector3d::Zero(), {Eigen::Vector3d(1, 1, 1)});
  EXPECT_THROW(voxelsOfChangedPoints(a, {1, 0}, a, {1}, 0.5), Error);
  EXPECT_THROW(voxelsOfChangedPoints(a, {1}, a, {}, 0.5), Error);
  EXPECT_THROW(voxelsOfChangedPoints(a, {1}, a, {1}, 0.0), Error);
  EXPECT_TRUE(voxelsOfChangedPoints(a, {0}, a, {0}, 0.5).empty());
}
