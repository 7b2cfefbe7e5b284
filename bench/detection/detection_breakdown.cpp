// detection_breakdown: where volchange's detector errs on the synthetic demolition series. Per pair,
// precision / recall / F1 over both clouds and the false positives and false negatives by point class
// (ground, building, vegetation, ...), for a chosen seed and point spacing, so that accuracy work is
// judged on more than one scene. --family runs it on a family of family_scene.h instead (yard,
// airborne_lidar, earthworks, facade). Per class, the truth's changed points by the stage that lost them:
// outside every changed node of the coarse depth, inside one but not in or next to a changed finest
// voxel (the finer depths' threshold), a candidate the point-level rules rejected, or dropped by the
// component filter (min_component / min_component_extent).

#include <volchange/filters/change_accuracy.h>
#include <volchange/filters/changed_point_voxels.h>
#include <volchange/filters/hierarchical_octree_comparator.h>
#include <volchange/filters/volume_from_changed_voxels.h>
#include <volchange/scene/demolition_scene.h>
#include <volchange/scene/family_scene.h>

#include "command_line.h"

#include <boost/program_options.hpp>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <unordered_set>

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

/// The voxels of one depth's changed nodes, by integer key, to ask whether a point lies in (or next to) one.
class ChangedNodeSet {
 public:
  ChangedNodeSet(const ChangedVoxels& voxels, const Eigen::Vector3d& cube_min, double size) : cube_min_(cube_min), size_(size) {
    for (const ChangedVoxel& v : voxels) keys_.insert(pack(((v.center - cube_min) / size).array().floor().cast<int>()));
  }
  /// Whether the voxel of \p p (local frame), or with \p reach one of its 26 neighbours, is changed.
  bool holds(const Eigen::Vector3d& p, int reach) const {
    const Eigen::Array3i k = ((p - cube_min_) / size_).array().floor().cast<int>();
    for (int dx = -reach; dx <= reach; ++dx)
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dz = -reach; dz <= reach; ++dz)
          if (keys_.count(pack(k + Eigen::Array3i(dx, dy, dz)))) return true;
    return false;
  }

 private:
  static long pack(const Eigen::Array3i& k) { return (long(k.x()) * 65536 + k.y()) * 65536 + k.z(); }
  Eigen::Vector3d cube_min_;
  double size_;
  std::unordered_set<long> keys_;
};

/// Where the truth's changed points of each class were lost (see the file comment).
struct StageLosses {
  enum Stage { Coarse, Finer, PointRules, Components, Found, kStages };
  std::array<std::array<std::size_t, kStages>, kClasses> count{};
  void add(const PointCloud& cloud, const Eigen::Vector3d& frame_shift, const std::vector<std::uint8_t>& truth,
           const std::vector<std::uint8_t>& point_class, const std::vector<std::uint8_t>& flags,
           const std::vector<std::uint8_t>& flags_without_components, const ChangedNodeSet& coarse,
           const ChangedNodeSet& finest) {
    for (std::size_t i = 0; i < truth.size(); ++i) {
      if (!truth[i]) continue;
      const Eigen::Vector3d p = cloud.points[i].cast<double>() + frame_shift;
      const Stage s = flags[i]                      ? Found
                      : flags_without_components[i] ? Components
                      : finest.holds(p, 1)          ? PointRules
                      : coarse.holds(p, 0)          ? Finer
                                                    : Coarse;
      ++count[std::min<std::size_t>(point_class[i], kClasses - 1)][s];
    }
  }
  void print() const {
    std::printf("  truth-changed points by the stage that lost them:\n  %-20s %10s %10s %10s %10s %10s\n", "class",
                "coarse", "finer", "point rule", "component", "found");
    for (int c = 0; c < kClasses; ++c) {
      std::size_t total = 0;
      for (auto n : count[c]) total += n;
      if (total == 0) continue;
      std::printf("  %-20s", scene::pointClassName(static_cast<scene::PointClass>(c)));
      for (auto n : count[c]) std::printf(" %10zu", n);
      std::printf("\n");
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
    ("family", po::value<std::string>(), "a scene family of family_scene.h (yard, airborne_lidar, earthworks, facade) "
     "instead of the demolition series, at --seed")
    ("control", "with --family: its no-change control")
    ("min-component-extent", po::value(&options.min_component_extent)->default_value(options.min_component_extent),
     "detector min component extent, m")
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
     "PREFIX_FROM_TO_truth.csv, to see which cells a volume difference comes from")
    ("points", po::value<std::string>(),
     "every point of both dates as CSV, PREFIX_FROM_TO.csv: date (0 reference, 1 target), x, y, z (the "
     "reference's local frame), class, truth changed, flagged, flagged before the component filter");
  po::variables_map vm;
  if (!bench::parseCommandLine(argc, argv, desc, vm)) return 0;
  scene::Series series;
  if (vm.count("family")) {
    scene::FamilyOptions family_options;
    family_options.seed = scene_options.seed;
    family_options.no_change = vm.count("control") > 0;
    series = scene::generateFamilyPair(scene::familyFromName(vm["family"].as<std::string>()), family_options);
  } else {
    series = scene::generateDemolitionSeries(scene_options);
  }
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
    std::printf("  surface distance %.4f m\n", summary.surface_distance);
    std::printf("  plane distance %.4f m from the spread: cross-date median %.4f m, own noise %.4f m (ratio %.2f)\n",
                summary.plane_distance, summary.cross_plane_median, summary.own_plane_median,
                summary.own_plane_median > 0.0 ? summary.cross_plane_median / summary.own_plane_median : 0.0);
    for (const auto& d : summary.depths)
      std::printf("  depth %d (%.3f m): %zu examined, %zu changed\n", d.depth, d.leaf_size, d.nodes_examined, d.nodes_changed);
    for (const std::string& w : summary.warnings) std::printf("  warning: %s\n", w.c_str());
    {
      // The same comparison without the component filter: what the point-level rules kept.
      HierarchicalOctreeComparator::Options no_components = options;
      no_components.min_component = 1;
      no_components.min_component_extent = 0.0;
      HierarchicalOctreeComparator raw;
      raw.setOptions(no_components);
      raw.setReferenceCloud(from.cloud);
      raw.setTargetCloud(to.cloud);
      raw.compute();
      const ChangedNodeSet coarse(comparator.changedVoxels(summary.coarse_depth), summary.cube_min,
                                  summary.cube_size / std::ldexp(1.0, summary.coarse_depth));
      const ChangedNodeSet finest(comparator.changedVoxels(summary.depth), summary.cube_min, summary.leaf_size);
      StageLosses losses;
      losses.add(from.cloud, Eigen::Vector3d::Zero(), truth.reference_changed, from.point_class, comparator.referenceChanged(),
                 raw.referenceChanged(), coarse, finest);
      losses.add(to.cloud, to.cloud.shift - from.cloud.shift, truth.target_changed, to.point_class, comparator.targetChanged(),
                 raw.targetChanged(), coarse, finest);
      losses.print();
      if (vm.count("points")) {
        const std::string path = vm["points"].as<std::string>() + "_" + std::to_string(truth.from) + "_" +
                                 std::to_string(truth.to) + ".csv";
        std::FILE* out = std::fopen(path.c_str(), "w");
        if (!out) throw Error("cannot write " + path);
        std::fprintf(out, "date,x,y,z,class,truth,flagged,raw\n");
        const auto write = [&](int date, const scene::SurveyDate& d, const std::vector<std::uint8_t>& t,
                               const std::vector<std::uint8_t>& flagged, const std::vector<std::uint8_t>& raw_flagged) {
          const Eigen::Vector3d to_reference = d.cloud.shift - from.cloud.shift;
          for (std::size_t i = 0; i < d.cloud.size(); ++i) {
            const Eigen::Vector3d p = d.cloud.points[i].cast<double>() + to_reference;
            std::fprintf(out, "%d,%.3f,%.3f,%.3f,%d,%d,%d,%d\n", date, p.x(), p.y(), p.z(), int(d.point_class[i]),
                         int(t[i]), int(flagged[i]), int(raw_flagged[i]));
          }
        };
        write(0, from, truth.reference_changed, comparator.referenceChanged(), raw.referenceChanged());
        write(1, to, truth.target_changed, comparator.targetChanged(), raw.targetChanged());
        std::fclose(out);
      }
    }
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
