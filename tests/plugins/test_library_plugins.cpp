// Each volchange plugin, loaded through the host, gives what the library call it wraps gives.
#include "lattice_pair.h"

#include <volchange/filters/hierarchical_octree_comparator.h>
#include <volchange/filters/volume_from_changed_voxels.h>
#include <volchange/plugins/plugin.h>
#include <volchange/plugins/plugin_search.h>

#include "test_support.h"

#include <gmock/gmock.h>

using namespace volchange;
using namespace volchange::plugins;

namespace {

std::shared_ptr<Plugin> builtPlugin(const std::string& name) {
  return Plugin::load(std::string(VOLCHANGE_PLUGIN_BUILD_DIR) + "/volchange_" + name + ".so");
}

std::vector<double> field(const PointCloud& c, const std::string& name) {
  const ScalarField* f = c.field(name);
  return f ? f->values : std::vector<double>{};
}

template <typename T>
std::vector<double> asDoubles(const std::vector<T>& v) {
  return {v.begin(), v.end()};
}

struct LibraryResult {
  HierarchicalOctreeComparator::Summary detection;
  VolumeFromChangedVoxels::Summary volume;
  ChangedVoxels voxels;
  std::vector<double> reference_changed, target_changed, reference_scores, target_scores;
};

LibraryResult library(const PointCloud& reference, const PointCloud& target, int threads) {
  HierarchicalOctreeComparator::Options o;
  o.threads = threads;
  HierarchicalOctreeComparator comparator;
  comparator.setOptions(o);
  comparator.setReferenceCloud(reference);
  comparator.setTargetCloud(target);
  LibraryResult r;
  r.detection = comparator.compute();
  r.voxels = comparator.finestChangedVoxels();
  r.reference_changed = asDoubles(comparator.referenceChanged());
  r.target_changed = asDoubles(comparator.targetChanged());
  r.reference_scores = asDoubles(comparator.referenceScores());
  r.target_scores = asDoubles(comparator.targetScores());
  VolumeFromChangedVoxels volume;
  volume.setReferenceCloud(reference);
  volume.setTargetCloud(target);
  volume.setChangedVoxels(r.voxels);
  r.volume = volume.compute();
  return r;
}

}  // namespace

TEST(LibraryPlugins, DiscoveredInTheBuildTree) {
  const Discovery d = discoverPlugins({VOLCHANGE_PLUGIN_BUILD_DIR});
  std::vector<std::string> names;
  for (const auto& p : d.plugins) names.push_back(p->info().name);
  EXPECT_THAT(names, ::testing::IsSupersetOf({"detect", "volume"}));
  EXPECT_TRUE(d.errors.empty()) << d.errors.front();
}

TEST(LibraryPlugins, DetectGivesTheLibraryResult) {
  const test::LatticePair pair = test::makeLatticePair();
  const LibraryResult expected = library(pair.reference, pair.target, 0);
  auto plugin = builtPlugin("detect");
  RunOptions options;
  options.params["threads"] = "1";  // the library promises the same result whatever the thread count
  int progress_calls = 0;
  options.progress = [&](const std::string&, double) { return ++progress_calls > 0; };
  const RunOutput out = plugin->run("detect", {&pair.reference, &pair.target}, options);

  EXPECT_EQ(field(out.cloud("reference"), "changed"), expected.reference_changed);
  EXPECT_EQ(field(out.cloud("target"), "changed"), expected.target_changed);
  EXPECT_EQ(field(out.cloud("reference"), "change_score"), expected.reference_scores);
  EXPECT_EQ(field(out.cloud("target"), "change_score"), expected.target_scores);
  EXPECT_EQ(out.value("removed_m3"), expected.volume.removed_m3);
  EXPECT_EQ(out.value("added_m3"), expected.volume.added_m3);
  EXPECT_EQ(out.value("reference_changed"), static_cast<double>(expected.detection.reference_changed));
  const PointCloud& voxels = out.cloud("changed_voxels");
  ASSERT_EQ(voxels.size(), expected.voxels.size());
  for (std::size_t i = 0; i < voxels.size(); ++i) {
    EXPECT_LT((voxels.global(i) - (expected.voxels[i].center + pair.reference.shift)).norm(), 1e-4);
    EXPECT_EQ(field(voxels, "sign")[i], expected.voxels[i].sign);
  }
  EXPECT_GT(progress_calls, 0);
  // The scene's change is found at all (the detector's own accuracy is tested with the detector).
  EXPECT_GT(expected.detection.reference_changed, 0u);
  EXPECT_GT(expected.volume.removed_m3, 0.0);
  std::cout << "lattice pair: removed " << out.value("removed_m3") << " m3 (truth " << test::LatticePair::kRemovedM3
            << "), added " << out.value("added_m3") << " m3 (truth " << test::LatticePair::kAddedM3 << ")\n";
}

TEST(LibraryPlugins, DetectRejectsBadOptionsWithTheLibraryMessage) {
  const test::LatticePair pair = test::makeLatticePair();
  RunOptions options;
  options.params["subvoxels"] = "5";
  try {
    builtPlugin("detect")->run("detect", {&pair.reference, &pair.target}, options);
    FAIL() << "subvoxels 5 accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("plugin detect, action detect: "));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("subvoxels"));
  }
}

TEST(LibraryPlugins, VolumeGivesTheLibraryResult) {
  const test::LatticePair pair = test::makeLatticePair();
  const RunOutput detected = builtPlugin("detect")->run("detect", {&pair.reference, &pair.target});
  const PointCloud& voxel_cloud = detected.cloud("changed_voxels");

  // The library on exactly the voxels the volume plugin receives (centres crossed the boundary as floats).
  ChangedVoxels voxels;
  for (std::size_t i = 0; i < voxel_cloud.size(); ++i) {
    ChangedVoxel v;
    v.center = voxel_cloud.global(i) - pair.reference.shift;
    v.size = field(voxel_cloud, "size")[i];
    v.score = field(voxel_cloud, "score")[i];
    v.depth = static_cast<std::uint8_t>(field(voxel_cloud, "depth")[i]);
    v.sign = static_cast<std::int8_t>(field(voxel_cloud, "sign")[i]);
    voxels.push_back(v);
  }
  VolumeFromChangedVoxels::Options o;
  o.grid_size = 0.5;
  VolumeFromChangedVoxels volume;
  volume.setOptions(o);
  volume.setReferenceCloud(pair.reference);
  volume.setTargetCloud(pair.target);
  volume.setChangedVoxels(voxels);
  const auto expected = volume.compute();

  RunOptions options;
  options.params["grid_size"] = "0.5";
  const RunOutput out = builtPlugin("volume")->run("volume", {&pair.reference, &pair.target, &voxel_cloud}, options);
  EXPECT_EQ(out.value("removed_m3"), expected.removed_m3);
  EXPECT_EQ(out.value("added_m3"), expected.added_m3);
  EXPECT_EQ(out.value("grid_size"), 0.5);
  const PointCloud& cells = out.cloud("cells");
  ASSERT_EQ(cells.size(), expected.cells.size());
  double removed = 0.0;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    EXPECT_EQ(field(cells, "height_change")[i], expected.cells[i].height_change);
    removed += std::max(0.0, -field(cells, "height_change")[i]) * 0.25;
  }
  // V = sum s^2 h over the cells the plugin returned (with the change of the cells within their noise
  // that join no detected change, which the estimate leaves to the interval).
  const double counted = expected.removed_m3 + expected.removed_interval.undetected_m3;
  EXPECT_NEAR(removed, counted, 1e-6 * std::max(1.0, counted));
}

TEST(LibraryPlugins, VolumeNamesAMissingVoxelField) {
  const test::LatticePair pair = test::makeLatticePair();
  PointCloud voxels;
  voxels.points.emplace_back(1.0f, 1.0f, 1.0f);
  voxels.addField("size", FieldType::Float32).values[0] = 0.5;
  try {
    builtPlugin("volume")->run("volume", {&pair.reference, &pair.target, &voxels});
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("no field 'score'"));
  }
}
