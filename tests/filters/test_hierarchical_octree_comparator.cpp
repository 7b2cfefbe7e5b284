#include <volchange/common/error.h>
#include <volchange/filters/change_octree.h>
#include <volchange/filters/hierarchical_octree_comparator.h>
#include <volchange/filters/volume_from_changed_voxels.h>

#include "synthetic_site.h"
#include "test_support.h"

#include <octomap/AbstractOcTree.h>

#include <limits>
#include <memory>

using namespace volchange;
using volchange::test::LabelledCloud;
using volchange::test::SurfaceSampler;
using volchange::test::compare;

namespace {

const Eigen::Vector3d kBoxLo(25, 25, 0), kBoxHi(29, 29, 3);

bool underBox(const Eigen::Vector3d& p) {
  return p.x() > kBoxLo.x() && p.x() < kBoxHi.x() && p.y() > kBoxLo.y() && p.y() < kBoxHi.y();
}

/// The site with the box standing on the ground (label 1 on the box).
LabelledCloud siteWithBox(std::uint32_t seed) {
  SurfaceSampler sampler(seed, test::kSiteSpacing, test::kSiteNoise);
  LabelledCloud c;
  test::addSite(sampler, c, underBox);
  sampler.box(c, kBoxLo, kBoxHi, 1);
  return c;
}

/// The site after the box went: the ground it stood on is now seen (label 1: it was inside the box).
LabelledCloud siteWithoutBox(std::uint32_t seed, double spacing = test::kSiteSpacing) {
  SurfaceSampler sampler(seed, spacing, test::kSiteNoise);
  LabelledCloud c;
  test::addSite(sampler, c, underBox);
  sampler.rectangle(c, kBoxLo, {kBoxHi.x() - kBoxLo.x(), 0, 0}, {0, kBoxHi.y() - kBoxLo.y(), 0}, 1);
  return c;
}

const auto isChanged = [](std::uint8_t l) { return l == 1; };
const auto isStable = [](std::uint8_t l) { return l == 0; };

}  // namespace

// The component test: the removed box (recall 0.97) and the ground it stood on (0.9), nothing
// else, every changed voxel touching the box. Its walls' feet and corners, whose own neighbourhood (two
// walls and the ground) looks as scattered as a crown, are kept changed because the target holds only
// the ground within a voxel of them.
TEST(HierarchicalOctreeComparator, FindsARemovedBoxAndNothingElse) {
  const LabelledCloud reference = siteWithBox(1);
  const LabelledCloud target = siteWithoutBox(2);
  HierarchicalOctreeComparator comparator;
  const auto summary = compare(comparator, reference.cloud, target.cloud);
  EXPECT_GE(test::flaggedFraction(comparator.referenceChanged(), reference.label, isChanged), 0.97);
  EXPECT_LE(test::flaggedFraction(comparator.referenceChanged(), reference.label, isStable), 0.002);
  EXPECT_GE(test::flaggedFraction(comparator.targetChanged(), target.label, isChanged), 0.9);
  EXPECT_LE(test::flaggedFraction(comparator.targetChanged(), target.label, isStable), 0.002);
  ASSERT_FALSE(comparator.finestChangedVoxels().empty());
  for (const ChangedVoxel& v : comparator.finestChangedVoxels()) {
    // Every changed voxel touches the box.
    const Eigen::Vector3d half = Eigen::Vector3d::Constant(v.size / 2 + 0.05);
    EXPECT_TRUE(((v.center + half).array() >= kBoxLo.array()).all() && ((v.center - half).array() <= kBoxHi.array()).all())
        << v.center.transpose();
  }
  EXPECT_EQ(summary.reference_changed,
            static_cast<std::size_t>(std::count(comparator.referenceChanged().begin(), comparator.referenceChanged().end(), 1)));
}

// The component test, detector and volume together: the removed box's volume from the voxels the
// detector hands on, within a tenth of what counting every edge cell full or empty could be off by.
TEST(HierarchicalOctreeComparator, ARemovedBoxHasItsVolumeThroughTheVoxelsItHandsOn) {
  const LabelledCloud reference = siteWithBox(1);
  const LabelledCloud target = siteWithoutBox(2);
  HierarchicalOctreeComparator comparator;
  compare(comparator, reference.cloud, target.cloud);
  VolumeFromChangedVoxels volume;
  volume.setReferenceCloud(reference.cloud);
  volume.setTargetCloud(target.cloud);
  volume.setChangedVoxels(comparator.finestChangedVoxels());
  const VolumeFromChangedVoxels::Summary v = volume.compute();
  std::cout << v.FullReport();
  const Eigen::Vector3d size = kBoxHi - kBoxLo;
  const double truth = size.prod();
  const double quantisation = 2.0 * (size.x() + size.y()) * v.grid_size * size.z() / 2.0;
  EXPECT_NEAR(v.removed_m3, truth, 0.1 * quantisation) << "quantisation bound " << quantisation;
  EXPECT_LT(v.added_m3, 0.01 * truth);
}

TEST(HierarchicalOctreeComparator, AResampledNoisyCopyHasNoChange) {
  const LabelledCloud a = siteWithBox(3);
  const LabelledCloud b = siteWithBox(4);
  HierarchicalOctreeComparator comparator;
  const auto summary = compare(comparator, a.cloud, b.cloud);
  EXPECT_LE(summary.reference_changed, a.cloud.size() / 1000);
  EXPECT_LE(summary.target_changed, b.cloud.size() / 1000);
}

TEST(HierarchicalOctreeComparator, HalfTheDensityIsNotChange) {
  const LabelledCloud reference = siteWithoutBox(5);
  const LabelledCloud target = siteWithoutBox(6, test::kSiteSpacing * std::sqrt(2.0));
  HierarchicalOctreeComparator comparator;
  const auto summary = compare(comparator, reference.cloud, target.cloud);
  EXPECT_NEAR(summary.density_ratio, 2.0, 0.2);
  EXPECT_LE(summary.reference_changed, reference.cloud.size() / 1000);
  EXPECT_LE(summary.target_changed, target.cloud.size() / 1000);
}

TEST(HierarchicalOctreeComparator, ResultsDoNotDependOnTheThreadCount) {
  const LabelledCloud reference = siteWithBox(7);
  const LabelledCloud target = siteWithoutBox(8);
  HierarchicalOctreeComparator one, two;
  HierarchicalOctreeComparator::Options options;
  options.threads = 1;
  compare(one, reference.cloud, target.cloud, options);
  options.threads = 2;
  compare(two, reference.cloud, target.cloud, options);
  EXPECT_EQ(one.referenceChanged(), two.referenceChanged());
  EXPECT_EQ(one.targetChanged(), two.targetChanged());
  EXPECT_EQ(one.referenceScores(), two.referenceScores());
  EXPECT_EQ(one.targetScores(), two.targetScores());
  ASSERT_EQ(one.finestChangedVoxels().size(), two.finestChangedVoxels().size());
  for (std::size_t i = 0; i < one.finestChangedVoxels().size(); ++i) {
    EXPECT_EQ(one.finestChangedVoxels()[i].center, two.finestChangedVoxels()[i].center);
    EXPECT_EQ(one.finestChangedVoxels()[i].score, two.finestChangedVoxels()[i].score);
  }
}

// The method is coarse to fine by default: kAutoCoarseLevels depths above the automatic finest, finer
// depths only examining the children of changed nodes, and nothing of a 4 m box lost against scoring
// every node of the finest depth. An explicit coarse depth is kept as given.
TEST(HierarchicalOctreeComparator, TheDefaultRunsCoarseToFine) {
  const LabelledCloud reference = siteWithBox(1);
  const LabelledCloud target = siteWithoutBox(2);
  HierarchicalOctreeComparator hierarchy;
  const auto summary = compare(hierarchy, reference.cloud, target.cloud);
  EXPECT_TRUE(summary.warnings.empty()) << summary.FullReport();
  ASSERT_EQ(summary.coarse_depth, summary.depth - HierarchicalOctreeComparator::kAutoCoarseLevels);
  ASSERT_EQ(summary.depths.size(), static_cast<std::size_t>(HierarchicalOctreeComparator::kAutoCoarseLevels + 1));
  for (const auto& d : summary.depths) {
    EXPECT_GT(d.nodes_changed, 0u) << "depth " << d.depth;
    if (d.depth > summary.coarse_depth) {
      EXPECT_LT(d.nodes_examined, d.nodes_occupied) << "depth " << d.depth;
    }
  }
  HierarchicalOctreeComparator single;
  HierarchicalOctreeComparator::Options options;
  options.coarse_depth = summary.depth;
  const auto flat = compare(single, reference.cloud, target.cloud, options);
  ASSERT_EQ(flat.coarse_depth, summary.depth);
  ASSERT_EQ(flat.depths.size(), 1u);
  EXPECT_NEAR(test::flaggedFraction(hierarchy.referenceChanged(), reference.label, isChanged),
              test::flaggedFraction(single.referenceChanged(), reference.label, isChanged), 0.01);
  EXPECT_NEAR(test::flaggedFraction(hierarchy.targetChanged(), target.label, isChanged),
              test::flaggedFraction(single.targetChanged(), target.label, isChanged), 0.01);
}

// The two shifts flag the same points within the 0.1% asked, and the box is found as above.
TEST(HierarchicalOctreeComparator, WorksInTheReferenceShiftWhenTheShiftsDiffer) {
  LabelledCloud reference = siteWithBox(9);
  LabelledCloud target = siteWithoutBox(10);
  reference.cloud.shift = {512000.0, 5403000.0, 100.0};
  target.cloud.shift = reference.cloud.shift;
  HierarchicalOctreeComparator same;
  compare(same, reference.cloud, target.cloud);
  target.cloud.setShift({512100.0, 5402900.0, 0.0});
  HierarchicalOctreeComparator shifted;
  compare(shifted, reference.cloud, target.cloud);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < reference.cloud.size(); ++i) differ += same.referenceChanged()[i] != shifted.referenceChanged()[i];
  EXPECT_LE(differ, reference.cloud.size() / 1000);
  EXPECT_GE(test::flaggedFraction(shifted.referenceChanged(), reference.label, isChanged), 0.97);
}

TEST(HierarchicalOctreeComparator, WritesItsTreeAsAnOctoMapFile) {
  const LabelledCloud reference = siteWithBox(11);
  const LabelledCloud target = siteWithoutBox(12);
  HierarchicalOctreeComparator comparator;
  const auto summary = compare(comparator, reference.cloud, target.cloud);
  test::TempDir dir;
  comparator.writeOctoMap(dir.file("changes.ot"));
  std::unique_ptr<octomap::AbstractOcTree> read(octomap::AbstractOcTree::read(dir.file("changes.ot")));
  ASSERT_TRUE(read);
  EXPECT_EQ(read->getTreeType(), "ChangeOcTree");
  auto* tree = dynamic_cast<ChangeOcTree*>(read.get());
  ASSERT_NE(tree, nullptr);
  EXPECT_EQ(tree->size(), summary.tree_nodes);
  EXPECT_EQ(tree->getRoot()->getValue().reference_points, reference.cloud.size());
  EXPECT_EQ(tree->getRoot()->getValue().target_points, target.cloud.size());
}

TEST(HierarchicalOctreeComparator, RefusesBadOptionsAndEmptyClouds) {
  HierarchicalOctreeComparator::Options options;
  std::string why;
  options.subvoxels = 27;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("subvoxels"), std::string::npos);
  options.subvoxels = 8;
  options.depth = 15;
  EXPECT_FALSE(options.IsValid(&why));
  HierarchicalOctreeComparator comparator;
  EXPECT_THROW(comparator.setOptions(options), Error);
  PointCloud empty;
  const LabelledCloud some = siteWithoutBox(13);
  comparator.setReferenceCloud(empty);
  comparator.setTargetCloud(some.cloud);
  EXPECT_THROW(comparator.compute(), Error);
}

TEST(HierarchicalOctreeComparator, NamesTheFirstNonFinitePointWhateverTheThreads) {
  // Bad points in two of the bounds' chunks (65536 points each), the later chunk's found first by a thread.
  PointCloud good, bad;
  for (int i = 0; i < 150000; ++i) good.points.emplace_back(static_cast<float>(i % 400) * 0.1f, static_cast<float>(i / 400) * 0.1f, 0.0f);
  bad = good;
  bad.points[140000].y() = std::numeric_limits<float>::infinity();
  bad.points[70001].z() = std::numeric_limits<float>::quiet_NaN();
  for (int threads : {1, 2, 3}) {
    HierarchicalOctreeComparator comparator;
    HierarchicalOctreeComparator::Options options;
    options.threads = threads;
    comparator.setOptions(options);
    comparator.setReferenceCloud(good);
    comparator.setTargetCloud(bad);
    try {
      comparator.compute();
      ADD_FAILURE() << "no error at " << threads << " threads";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("target cloud: point 70001 has a non-finite coordinate"), std::string::npos)
          << e.what();
    }
  }
}
