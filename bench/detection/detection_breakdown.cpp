// detection_breakdown: where volchange's detector errs on the synthetic demolition series. Per pair,
// precision / recall / F1 over both clouds and the false positives and false negatives by point class
// (ground, building, vegetation, ...), for a chosen seed and point spacing, so that accuracy work is
// judged on more than one scene.

#include <volchange/filters/change_accuracy.h>
#include <volchange/filters/changed_point_voxels.h>
#include <volchange/filters/hierarchical_octree_comparator.h>
#include <volchange/filters/volume_from_changed_voxels.h>
#include <volchange/scene/demolition_scene.h>

#include "command_line.h"

#include <boost/program_options.hpp>

#include <array>
#include <chrono>
#include <cstdio>
#include <iostream>

using namespace volchange;

namespace {

constexpr int kClasses = 8;

struct ClassErrors {
  std::array<std::size_t, kClasses> false_positives{}, false_negatives{}, points{};
  void add(const std::vector<std::uint8_t>& flags, const std::vector<std::uint8_t>& truth,
           const std::vector<std::uint8_t>& point_class) {
    for (std::size_t i = 0; i < flags.size(); ++i) {
      const std::size_t c = std::min<std::size_t>(point_class[i], kClasses - 1);
      ++points[c];
      if (flags[i] && !truth[i]) ++false_positives[c];
      if (!flags[i] && truth[i]) ++false_negatives[c];
    }
  }
};

VolumeFromChangedVoxels::Options volume_options;

VolumeFromChangedVoxels::Summary volumeOf(const PointCloud& reference, const PointCloud& target, const ChangedVoxels& voxels) {
  VolumeFromChangedVoxels volume;
  volume.setOptions(volume_options);
  volume.setReferenceCloud(reference);
  volume.setTargetCloud(target);
  volume.setChangedVoxels(voxels);
  return volume.compute();
}

}  // namespace

int main(int argc, char** argv) {
  namespace po = boost::program_options;
  scene::SceneOptions scene_options;
  HierarchicalOctreeComparator::Options options;
  po::options_description desc("detection_breakdown options");
  desc.add_options()("help,h", "this help")
    ("seed", po::value(&scene_options.seed)->default_value(scene_options.seed), "scene seed")
    ("spacing", po::value(&scene_options.point_spacing)->default_value(scene_options.point_spacing), "point spacing, m")
    ("dates", po::value(&scene_options.dates)->default_value(scene_options.dates), "survey dates")
    ("scale", po::value(&scene_options.scale)->default_value(scene_options.scale), "site scale")
    ("depth", po::value(&options.depth)->default_value(options.depth), "detector depth (0 = automatic)")
    ("coarse-depth", po::value(&options.coarse_depth)->default_value(options.coarse_depth), "detector coarse depth")
    ("leaf-size", po::value(&options.leaf_size)->default_value(options.leaf_size), "detector leaf size, m")
    ("surface-distance", po::value(&options.surface_distance)->default_value(options.surface_distance),
     "detector surface distance, m (0 = automatic)")
    ("threshold", po::value(&options.threshold)->default_value(options.threshold), "detector threshold (0 = automatic)")
    ("min-component", po::value(&options.min_component)->default_value(options.min_component), "detector min component")
    ("threads", po::value(&options.threads)->default_value(options.threads), "detector threads")
    ("max-hole-size", po::value(&options.max_hole_size)->default_value(options.max_hole_size), "detector max hole size, m")
    ("displacement-reach", po::value(&options.displacement_reach)->default_value(options.displacement_reach),
     "detector displacement reach, m (0 = no displacement test)")
    ("disabled-rules", po::value(&options.disabled_rules)->default_value(options.disabled_rules),
     "detector PointRule bits switched off (ablation)")
    ("volumes", po::value<double>()->implicit_value(0.1),
     "also the removed / added volumes: from the detector's voxels, and from the voxels of edge ARG (m, "
     "default 0.1) of the detector's and of the truth's changed points")
    ("grid-size", po::value(&volume_options.grid_size)->default_value(volume_options.grid_size),
     "volume grid cell size, m (0 = automatic)")
    ("hole-fill-distance", po::value(&volume_options.hole_fill_distance)->default_value(volume_options.hole_fill_distance),
     "volume hole-fill distance, m")
    ("cells", po::value<std::string>(),
     "with --volumes: the per-cell height changes as CSV (global x,y), PREFIX_FROM_TO_detector.csv and "
     "PREFIX_FROM_TO_truth.csv, to see which cells a volume difference comes from");
  po::variables_map vm;
  if (!bench::parseCommandLine(argc, argv, desc, vm)) return 0;
  const scene::Series series = scene::generateDemolitionSeries(scene_options);
  bool ok = true;
  for (const scene::IntervalTruth& truth : series.intervals) {
    const scene::SurveyDate& from = series.dates[static_cast<std::size_t>(truth.from)];
    const scene::SurveyDate& to = series.dates[static_cast<std::size_t>(truth.to)];
    HierarchicalOctreeComparator comparator;
    comparator.setOptions(options);
    comparator.setReferenceCloud(from.cloud);
    comparator.setTargetCloud(to.cloud);
    const auto t0 = std::chrono::steady_clock::now();
    const auto summary = comparator.compute();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ChangeAccuracy accuracy;
    accuracy.add(comparator.referenceChanged(), truth.reference_changed);
    accuracy.add(comparator.targetChanged(), truth.target_changed);
    ClassErrors reference_errors, target_errors;
    reference_errors.add(comparator.referenceChanged(), truth.reference_changed, from.point_class);
    target_errors.add(comparator.targetChanged(), truth.target_changed, to.point_class);
    std::printf("pair %d->%d (%zu + %zu points, %.2f s): %s\n  %s\n", truth.from, truth.to, from.cloud.size(),
                to.cloud.size(), seconds, accuracy.report().c_str(), summary.BriefReport().c_str());
    std::printf("  plane distance %.4f m from the spread: cross-date median %.4f m, own noise %.4f m (ratio %.2f)\n",
                summary.plane_distance, summary.cross_plane_median, summary.own_plane_median,
                summary.own_plane_median > 0.0 ? summary.cross_plane_median / summary.own_plane_median : 0.0);
    for (const auto& d : summary.depths)
      std::printf("  depth %d (%.3f m): %zu examined, %zu changed\n", d.depth, d.leaf_size, d.nodes_examined, d.nodes_changed);
    for (const std::string& w : summary.warnings) std::printf("  warning: %s\n", w.c_str());
    std::printf("  %-20s %10s %10s %10s %10s\n", "class", "ref FP", "ref FN", "tgt FP", "tgt FN");
    for (int c = 0; c < kClasses; ++c) {
      if (reference_errors.points[c] + target_errors.points[c] == 0) continue;
      std::printf("  %-20s %10zu %10zu %10zu %10zu\n", scene::pointClassName(static_cast<scene::PointClass>(c)),
                  reference_errors.false_positives[c], reference_errors.false_negatives[c],
                  target_errors.false_positives[c], target_errors.false_negatives[c]);
    }
    if (vm.count("volumes")) {
      const double leaf = vm["volumes"].as<double>();
      const auto report = [&](const char* what, const VolumeFromChangedVoxels::Summary& v) {
        std::printf("  volume %-34s removed %9.2f m3 (%+6.2f%%)  added %8.2f m3 (analytic %.2f)\n", what, v.removed_m3,
                    truth.removed_m3 > 0 ? 100.0 * (v.removed_m3 - truth.removed_m3) / truth.removed_m3 : 0.0,
                    v.added_m3, truth.added_m3);
      };
      std::printf("  volume analytic                            removed %9.2f m3\n", truth.removed_m3);
      const auto detected = volumeOf(from.cloud, to.cloud, comparator.finestChangedVoxels());
      report("from the detector's voxels", detected);
      report("from its changed points' voxels",
             volumeOf(from.cloud, to.cloud, voxelsOfChangedPoints(from.cloud, comparator.referenceChanged(), to.cloud,
                                                                  comparator.targetChanged(), leaf)));
      const auto truth_fed = volumeOf(from.cloud, to.cloud, voxelsOfChangedPoints(from.cloud, truth.reference_changed,
                                                                                  to.cloud, truth.target_changed, leaf));
      report("from the truth's changed points' voxels", truth_fed);
      if (vm.count("cells")) {
        const std::string prefix = vm["cells"].as<std::string>() + "_" + std::to_string(truth.from) + "_" + std::to_string(truth.to);
        writeHeightChangeCsv(prefix + "_detector.csv", detected, from.cloud.shift);
        writeHeightChangeCsv(prefix + "_truth.csv", truth_fed, from.cloud.shift);
        std::printf("  cells: %s_{detector,truth}.csv (cells %.3f / %.3f m)\n", prefix.c_str(), detected.grid_size,
                    truth_fed.grid_size);
      }
    }
    ok = ok && accuracy.precision() >= 0.97 && accuracy.f1() >= 0.95;
  }
  std::printf("every pair precision >= 0.97 and F1 >= 0.95: %s\n", ok ? "yes" : "NO");
  return ok ? 0 : 1;
}
