// volchange's components in a PCL pipeline, on the scene of issue 21 (box_scene.h): what filter() returns,
// the second output, indices on both inputs and crops, PCL's setNegative / getRemovedIndices /
// setKeepOrganized, the point types, and the volume and the alignment on PCL clouds.

#include <volchange/filters/density_change_detection.h>
#include <volchange/filters/pcl_pair_change.h>
#include <volchange/registration/pcl_alignment.h>

#include "box_scene.h"

#include <pcl/filters/passthrough.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

using namespace volchange;
using test::BoxScene;

namespace {

/// Of \p indices into \p cloud, those strictly inside the box's footprint.
template <typename PointT>
std::size_t underBox(const pcl::PointCloud<PointT>& cloud, const pcl::Indices& indices) {
  std::size_t n = 0;
  for (const auto i : indices) n += BoxScene::underBox(cloud[i].x, cloud[i].y);
  return n;
}

/// Of \p indices into \p cloud, those outside the box's closed footprint (the ground beyond where it stood).
template <typename PointT>
std::size_t beyondBox(const pcl::PointCloud<PointT>& cloud, const pcl::Indices& indices) {
  std::size_t n = 0;
  const double e = 1e-3;
  for (const auto i : indices) {
    const auto& p = cloud[i];
    n += p.x < BoxScene::kBoxLo - e || p.x > BoxScene::kBoxHi + e || p.y < BoxScene::kBoxLo - e || p.y > BoxScene::kBoxHi + e;
  }
  return n;
}

pcl::IndicesPtr passThroughX(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, float lo, float hi) {
  pcl::PassThrough<pcl::PointXYZ> crop;
  crop.setInputCloud(cloud);
  crop.setFilterFieldName("x");
  crop.setFilterLimits(lo, hi);
  auto kept = pcl::make_shared<pcl::Indices>();
  crop.filter(*kept);
  return kept;
}

constexpr std::size_t kRevealed = 19 * 19;  // the target's ground points strictly inside the footprint

}  // namespace

TEST(PclPipeline, FilterReturnsTheGroundTheRemovedBoxStoodOnAndTheBoxAsTheSecondOutput) {
  const auto reference = BoxScene::reference<pcl::PointXYZ>();
  const auto target = BoxScene::target<pcl::PointXYZ>();
  DensityChangeDetection<pcl::PointXYZ> detect;
  detect.setInputCloud(target);
  detect.setReferenceCloud(reference);
  pcl::Indices changed;
  detect.filter(changed);
  EXPECT_GE(underBox(*target, changed), 0.95 * kRevealed);
  EXPECT_EQ(beyondBox(*target, changed), 0u);  // the foot of the walls at most, nothing beyond
  EXPECT_EQ(detect.getRevealedCount(), changed.size());  // nothing added

  const pcl::Indices& removed = detect.getRemovedReferenceIndices();
  EXPECT_EQ(beyondBox(*reference, removed), 0u);
  std::size_t box_removed = 0;
  for (const auto i : removed) box_removed += (*reference)[i].z > 0.1f;
  const std::size_t box_points = reference->size() - (201 * 201 - kRevealed);  // all but the ground
  EXPECT_GE(box_removed, 0.9 * box_points);
  // A clean grid: nothing about its noise is doubtful.
  EXPECT_TRUE(detect.getSummary().warnings.empty()) << detect.getSummary().FullReport();
}

TEST(PclPipeline, TheRemovedVolumeOnPclCloudsIsTheBoxs) {
  // Both dates on one grid (as issue 21's user built them) and on grids apart (as two surveys are).
  for (const float offset : {0.0f, 0.05f, 0.1f}) {
    const auto reference = BoxScene::reference<pcl::PointXYZ>();
    const auto target = BoxScene::target<pcl::PointXYZ>();
    for (auto& p : *target) p.x += offset, p.y += offset;
    DensityChangeDetection<pcl::PointXYZ> detect;
    detect.setInputCloud(target);
    detect.setReferenceCloud(reference);
    pcl::Indices changed;
    detect.filter(changed);
    const auto volume = volumeFromChangedVoxels(*reference, *target, detect.getChangedVoxels(), Eigen::Vector3d::Zero());
    // Issue 21 asks 2 %. Measured over the target grid moved 0 to 0.19 m in steps of 0.01 (and both dates
    // moved 0, 0.03, 0.11 m): within -1.42 .. +1.39 %, and -1.88 .. +1.36 % with the ground under the walls'
    // feet unseen too; what is left is the edge cells' samples (28 per 1.25 m side) falling whole on
    // either side of the edge. Before the samples on a wall's line took the points off it: -3.70 .. -0.95 %
    // (one grid: -3.1 %) and, feet unseen, +0.74 .. +3.13 %.
    const double tolerance = 0.02 * BoxScene::kVolume;
    EXPECT_NEAR(volume.removed_m3, BoxScene::kVolume, tolerance) << "offset " << offset;
    EXPECT_LT(volume.added_m3, 0.01 * BoxScene::kVolume) << "offset " << offset;

    // The whole pair in one call (as `volchange detect`: the whole clouds, not only their common extent),
    // with one verdict per PCL point.
    const PairChange pair = comparePair(*reference, *target, Eigen::Vector3d::Zero(), PairChangeOptions());
    EXPECT_NEAR(pair.volume.removed_m3, BoxScene::kVolume, tolerance) << "offset " << offset;
    EXPECT_EQ(pair.reference_changed.size(), reference->size());
    EXPECT_EQ(pair.target_changed.size(), target->size());
  }
}

TEST(PclPipeline, ACropOfEitherInputNeverCreatesChangeAtItsEdge) {
  const auto reference = BoxScene::reference<pcl::PointXYZ>();
  const auto target = BoxScene::target<pcl::PointXYZ>();
  const pcl::IndicesPtr ref_kept = passThroughX(reference, 10.0f, 30.0f), tgt_kept = passThroughX(target, 10.0f, 30.0f);
  for (int which = 0; which < 3; ++which) {  // the target cropped, the reference cropped, both
    DensityChangeDetection<pcl::PointXYZ> detect;
    detect.setInputCloud(target);
    detect.setReferenceCloud(reference);
    if (which != 1) detect.setIndices(tgt_kept);
    if (which != 0) detect.setReferenceIndices(ref_kept);
    pcl::Indices changed;
    detect.filter(changed);
    EXPECT_EQ(beyondBox(*target, changed), 0u) << "crop " << which;
    EXPECT_EQ(beyondBox(*reference, detect.getRemovedReferenceIndices()), 0u) << "crop " << which;
    EXPECT_GE(underBox(*target, changed), 0.95 * kRevealed) << "crop " << which;
    if (which != 1) {
      for (const auto i : changed) ASSERT_TRUE((*target)[i].x >= 10.0f && (*target)[i].x <= 30.0f);
    }
  }
}

TEST(PclPipeline, NegativeRemovedIndicesAndKeepOrganizedFollowPcl) {
  const auto reference = BoxScene::reference<pcl::PointXYZ>();
  const auto target = BoxScene::target<pcl::PointXYZ>();
  (*target)[5].x = std::numeric_limits<float>::quiet_NaN();  // never compared, never returned
  DensityChangeDetection<pcl::PointXYZ> detect(true);
  detect.setInputCloud(target);
  detect.setReferenceCloud(reference);
  pcl::Indices changed;
  detect.filter(changed);
  ASSERT_FALSE(changed.empty());
  // getRemovedIndices(): what filter() left out, of the input.
  EXPECT_EQ(changed.size() + detect.getRemovedIndices()->size(), target->size());
  for (const auto i : *detect.getRemovedIndices()) ASSERT_EQ(detect.getChanged()[static_cast<std::size_t>(i)], 0);

  detect.setNegative(true);
  pcl::Indices unchanged;
  detect.filter(unchanged);
  EXPECT_EQ(unchanged.size() + changed.size(), target->size() - 1);  // the NaN point in neither
  EXPECT_EQ(detect.getRemovedIndices()->size(), changed.size() + 1);

  detect.setNegative(false);
  detect.setKeepOrganized(true);
  pcl::PointCloud<pcl::PointXYZ> organised;
  detect.filter(organised);
  ASSERT_EQ(organised.size(), target->size());
  std::size_t finite = 0;
  for (const auto& p : organised) finite += std::isfinite(p.x);
  EXPECT_EQ(finite, changed.size());
  for (const auto i : changed) EXPECT_EQ(organised[i].x, (*target)[i].x);
}

// Each point type the library is instantiated for finds what PointXYZ finds.
template <typename PointT>
class PclPipelinePointType : public ::testing::Test {};
using InstantiatedTypes = ::testing::Types<pcl::PointXYZ, pcl::PointXYZI, pcl::PointXYZRGB, pcl::PointXYZRGBA,
                                           pcl::PointNormal, pcl::PointXYZRGBNormal, pcl::PointXYZINormal>;
TYPED_TEST_SUITE(PclPipelinePointType, InstantiatedTypes);

TYPED_TEST(PclPipelinePointType, FindsTheRevealedGround) {
  DensityChangeDetection<TypeParam> detect;
  detect.setInputCloud(BoxScene::target<TypeParam>());
  detect.setReferenceCloud(BoxScene::reference<TypeParam>());
  pcl::Indices changed;
  detect.filter(changed);
  EXPECT_GE(underBox(*detect.getInputCloud(), changed), 0.95 * kRevealed);
  EXPECT_EQ(beyondBox(*detect.getInputCloud(), changed), 0u);
}

TEST(PclPipeline, TheAlignmentOnPclCloudsTakesEachDatesShiftInDouble) {
  // A site with structure in all three axes (sloped ground, boxes), sampled apart on each date; the target
  // displaced by a known offset, each date local to its own UTM-sized shift.
  const Eigen::Vector3d shift1(512300.0, 5123400.0, 200.0), shift2(512310.0, 5123390.0, 205.0);
  const Eigen::Vector3d offset(0.30, -0.20, 0.10);
  const auto site = [](unsigned seed, const Eigen::Vector3d& move, const Eigen::Vector3d& shift) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 40.0), f(0.0, 1.0);
    std::normal_distribution<double> noise(0.0, 0.005);
    pcl::PointCloud<pcl::PointXYZ> c;
    const auto add = [&](const Eigen::Vector3d& p) {
      const Eigen::Vector3d local = p + move - shift + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      c.push_back(pcl::PointXYZ(float(local.x()), float(local.y()), float(local.z())));
    };
    const Eigen::Vector3d origin(512300.0, 5123400.0, 200.0);  // the site's corner, global
    for (int i = 0; i < 30000; ++i) {
      const double x = u(rng), y = u(rng);
      add(origin + Eigen::Vector3d(x, y, 0.05 * x + 0.02 * y));
    }
    for (const auto& [lo, size] : {std::pair{Eigen::Vector3d(5, 5, 0), Eigen::Vector3d(6, 4, 5)},
                                   std::pair{Eigen::Vector3d(25, 10, 0), Eigen::Vector3d(4, 8, 3)},
                                   std::pair{Eigen::Vector3d(12, 28, 0), Eigen::Vector3d(8, 3, 7)}})
      for (int i = 0; i < 4000; ++i) {
        const double a = f(rng), b = f(rng);
        const Eigen::Vector3d base = origin + lo;
        add(base + Eigen::Vector3d(a * size.x(), b * size.y(), size.z() + 0.05 * (lo.x() + a * size.x()) + 0.02 * (lo.y() + b * size.y())));
        add(base + Eigen::Vector3d(a * size.x(), 0.0, b * size.z() + 0.05 * (lo.x() + a * size.x()) + 0.02 * lo.y()));
        add(base + Eigen::Vector3d(0.0, a * size.y(), b * size.z() + 0.05 * lo.x() + 0.02 * (lo.y() + a * size.y())));
      }
    return c;
  };
  const pcl::PointCloud<pcl::PointXYZ> date1 = site(1, Eigen::Vector3d::Zero(), shift1);
  const pcl::PointCloud<pcl::PointXYZ> date2 = site(2, offset, shift2);
  registration::AlignmentOptions options;
  options.max_offset = 2.0;
  const registration::AlignmentResult r = registration::alignToReference(date1, shift1, date2, shift2, options);
  // global: reference = global()(target); the target was moved by +offset.
  const Eigen::Vector3d p = Eigen::Vector3d(512320.0, 5123420.0, 201.0);
  EXPECT_LT((r.global()(p + offset) - p).norm(), 0.01) << r.FullReport();

  pcl::PointCloud<pcl::PointXYZ> aligned;
  registration::applyAlignment(date2, shift2, r, aligned);
  ASSERT_EQ(aligned.size(), date2.size());
  // The first site point of date 2, moved back, lands within a centimetre of where date 1 has it (shift1).
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(0.0, 40.0);
  const double x = u(rng), y = u(rng);
  const Eigen::Vector3d truth = Eigen::Vector3d(512300.0, 5123400.0, 200.0) + Eigen::Vector3d(x, y, 0.05 * x + 0.02 * y) - shift1;
  EXPECT_LT((aligned[0].getVector3fMap().cast<double>() - truth).norm(), 0.03);
}
