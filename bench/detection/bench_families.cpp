// bench_families: volchange's change detector on the scene families it was not developed on
// (sample_data/scene: yard, sparse airborne LiDAR, earthworks, facade; each with its no-change
// control), against PCL's octree change detector and cloud-to-cloud distance on the same clouds.
// One table per family: per seed, precision / recall / F1 over both clouds of the change pair, the
// recall of the moving small objects' points (yard: cars, containers, pallets), the share of the
// outliers in free space flagged, and the share of the control's points flagged; then the worst seed.
// The anchors are swept on each change pair and keep their best F1 (the truth picks their leaf and
// threshold); on the control they run at the setting their change pair chose.
// --ablation adds, per family, the worst and mean F1 with each point-level rule of the detector off.

#include "anchors.h"

#include <volchange/filters/change_accuracy.h>
#include <volchange/filters/hierarchical_octree_comparator.h>
#include <volchange/scene/family_scene.h>

#include "command_line.h"

#include <boost/program_options.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <vector>

using namespace volchange;

namespace {

/// What one method did on one pair.
struct Score {
  ChangeAccuracy accuracy;
  std::size_t small_changed = 0, small_found = 0;   ///< truth-changed points of moving small objects
  std::size_t free_outliers = 0, outliers_flagged = 0;  ///< outliers the truth leaves unchanged
  std::size_t points = 0, flagged = 0;
  double parameter = 0.0;
  double seconds = 0.0;
  double smallRecall() const { return small_changed ? double(small_found) / double(small_changed) : 1.0; }
  double outlierShare() const { return free_outliers ? double(outliers_flagged) / double(free_outliers) : 0.0; }
  double flaggedShare() const { return points ? double(flagged) / double(points) : 0.0; }
};

bool smallObject(std::uint8_t c) {
  return c == static_cast<std::uint8_t>(scene::PointClass::Vehicle) || c == static_cast<std::uint8_t>(scene::PointClass::Container);
}

Score score(const scene::Series& pair, const bench::PairFlags& flags) {
  Score s;
  const scene::IntervalTruth& t = pair.intervals[0];
  s.accuracy.add(flags.reference, t.reference_changed);
  s.accuracy.add(flags.target, t.target_changed);
  const std::vector<std::uint8_t>* f[2] = {&flags.reference, &flags.target};
  const std::vector<std::uint8_t>* truth[2] = {&t.reference_changed, &t.target_changed};
  for (int d = 0; d < 2; ++d) {
    const auto& classes = pair.dates[static_cast<std::size_t>(d)].point_class;
    for (std::size_t i = 0; i < classes.size(); ++i) {
      const bool flagged = (*f[d])[i] != 0, changed = (*truth[d])[i] != 0;
      ++s.points;
      s.flagged += flagged;
      if (changed && smallObject(classes[i])) ++s.small_changed, s.small_found += flagged;
      if (!changed && classes[i] == static_cast<std::uint8_t>(scene::PointClass::Outlier))
        ++s.free_outliers, s.outliers_flagged += flagged;
    }
  }
  return s;
}

HierarchicalOctreeComparator::Options detector_options;
bool verbose = false;

Score runVolchange(const scene::Series& pair, const HierarchicalOctreeComparator::Options& options) {
  HierarchicalOctreeComparator comparator;
  comparator.setOptions(options);
  comparator.setReferenceCloud(pair.dates[0].cloud);
  comparator.setTargetCloud(pair.dates[1].cloud);
  const auto t0 = std::chrono::steady_clock::now();
  const auto summary = comparator.compute();
  if (verbose)
    std::printf("     %s; surface %.3f m, plane %.3f m, %zu without evidence, components %zu kept %zu dropped\n",
                summary.BriefReport().c_str(), summary.surface_distance, summary.plane_distance,
                summary.points_without_free_space_evidence, summary.components_kept, summary.components_dropped);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Score s = score(pair, {comparator.referenceChanged(), comparator.targetChanged()});
  s.seconds = seconds;
  if (verbose) {
    // False positives and negatives by point class.
    std::size_t fp[8] = {}, fn[8] = {};
    const std::vector<std::uint8_t>* flags[2] = {&comparator.referenceChanged(), &comparator.targetChanged()};
    const std::vector<std::uint8_t>* truth[2] = {&pair.intervals[0].reference_changed, &pair.intervals[0].target_changed};
    for (int d = 0; d < 2; ++d)
      for (std::size_t i = 0; i < flags[d]->size(); ++i) {
        const std::size_t c = std::min<std::size_t>(pair.dates[static_cast<std::size_t>(d)].point_class[i], 7);
        fp[c] += (*flags[d])[i] && !(*truth[d])[i];
        fn[c] += !(*flags[d])[i] && (*truth[d])[i];
      }
    std::printf("     FP/FN by class:");
    for (int c = 0; c < 8; ++c)
      if (fp[c] + fn[c]) std::printf(" %s %zu/%zu", scene::pointClassName(static_cast<scene::PointClass>(c)), fp[c], fn[c]);
    std::printf("\n");
  }
  return s;
}

std::vector<int> parseSeeds(const std::string& text) {
  std::vector<int> seeds;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    const auto dash = item.find('-');
    const int a = std::stoi(item.substr(0, dash)), b = dash == std::string::npos ? a : std::stoi(item.substr(dash + 1));
    for (int s = a; s <= b; ++s) seeds.push_back(s);
  }
  return seeds;
}

struct Worst {
  double precision = 1.0, f1 = 1.0, small_recall = 1.0, outliers = 0.0, control = 0.0;
  int f1_seed = 0;
  void add(const Score& change, const Score& control_score, int seed) {
    precision = std::min(precision, change.accuracy.precision());
    if (change.accuracy.f1() < f1) f1 = change.accuracy.f1(), f1_seed = seed;
    small_recall = std::min(small_recall, change.smallRecall());
    outliers = std::max({outliers, change.outlierShare(), control_score.outlierShare()});
    control = std::max(control, control_score.flaggedShare());
  }
};

void row(int seed, const char* method, const Score& change, const Score& control, const char* parameter) {
  std::printf("%4d %-22s %9.4f %9.4f %9.4f %9.4f %9.4f %10.5f %9s %7.2f\n", seed, method, change.accuracy.precision(),
              change.accuracy.recall(), change.accuracy.f1(), change.smallRecall(), std::max(change.outlierShare(), control.outlierShare()),
              control.flaggedShare(), parameter, change.seconds);
}

/// The point-level rules an ablation switches off, one at a time.
struct Rule {
  const char* name;
  void (*off)(HierarchicalOctreeComparator::Options&);
};

}  // namespace

int main(int argc, char** argv) {
  namespace po = boost::program_options;
  std::string families_text = "yard,airborne_lidar,earthworks,facade", seeds_text = "4-6";
  bool anchors = true, ablation = false;
  po::options_description desc("bench_families options");
  desc.add_options()("help,h", "this help")
    ("families", po::value(&families_text)->default_value(families_text), "comma-separated families")
    ("seeds", po::value(&seeds_text)->default_value(seeds_text),
     "seeds, e.g. 1-3 or 1,5 (the defaults were tuned on 1-3: report on others)")
    ("threads", po::value(&detector_options.threads)->default_value(0), "detector threads (0: all cores)")
    ("min-component", po::value(&detector_options.min_component), "detector min component (default: its own)")
    ("min-component-extent", po::value(&detector_options.min_component_extent), "detector min component extent, m")
    ("max-hole-size", po::value(&detector_options.max_hole_size), "detector max hole size, m")
    ("displacement-reach", po::value(&detector_options.displacement_reach), "detector displacement reach, m")
    ("leaf-size", po::value(&detector_options.leaf_size), "detector leaf size, m (default: automatic)")
    ("surface-distance", po::value(&detector_options.surface_distance), "detector surface distance, m")
    ("plane-distance", po::value(&detector_options.plane_distance), "detector plane distance, m")
    ("disabled-rules", po::value(&detector_options.disabled_rules), "detector PointRule bits switched off (a sum, e.g. 128: seen through)")
    ("verbose", "the detector's brief report on each pair")
    ("no-anchors", "skip PCL's detector and C2C (faster)")
    ("ablation", "also F1 per family with each point-level rule off");
  po::variables_map vm;
  if (!bench::parseCommandLine(argc, argv, desc, vm)) return 0;
  anchors = !vm.count("no-anchors");
  ablation = vm.count("ablation") > 0;
  verbose = vm.count("verbose") > 0;
  const std::vector<int> seeds = parseSeeds(seeds_text);
  std::vector<scene::Family> families;
  {
    std::stringstream in(families_text);
    for (std::string name; std::getline(in, name, ',');) families.push_back(scene::familyFromName(name));
  }
  bool all_hold = true;
  for (const scene::Family family : families) {
    std::printf("\n== %s (seeds %s): change pair P / R / F1, moving small objects' recall, free outliers flagged, "
                "no-change control flagged\n", scene::familyName(family), seeds_text.c_str());
    std::printf("%4s %-22s %9s %9s %9s %9s %9s %10s %9s %7s\n", "seed", "method", "precision", "recall", "F1", "small rec",
                "outliers", "control", "parameter", "seconds");
    Worst worst[3];
    std::vector<scene::Series> changes, controls;
    for (const int seed : seeds) {
      scene::FamilyOptions options;
      options.seed = static_cast<std::uint32_t>(seed);
      changes.push_back(scene::generateFamilyPair(family, options));
      options.no_change = true;
      controls.push_back(scene::generateFamilyPair(family, options));
      const scene::Series& change = changes.back();
      const scene::Series& control = controls.back();
      const Score ours = runVolchange(change, detector_options), ours_control = runVolchange(control, detector_options);
      row(seed, "volchange (defaults)", ours, ours_control, "-");
      worst[0].add(ours, ours_control, seed);
      if (anchors) {
        const double spacing = change.options.point_spacing;
        const bench::PairAnchors a(change.dates[0].cloud, change.dates[1].cloud);
        const bench::PairAnchors ac(control.dates[0].cloud, control.dates[1].cloud);
        const bench::PairTruth labels{change.intervals[0].reference_changed, change.intervals[0].target_changed};
        std::vector<double> leaves, thresholds;
        for (const double k : {1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0, 12.0}) leaves.push_back(k * spacing);
        for (double k = 0.5; k <= 10.0; k *= 1.2) thresholds.push_back(k * spacing);
        const bench::Best octree = bench::bestOctree(a, labels, leaves);
        const bench::Best c2c = bench::bestNearest(a, labels, thresholds);
        char text[32];
        Score o = score(change, a.octree(octree.parameter)), oc = score(control, ac.octree(octree.parameter));
        std::snprintf(text, sizeof text, "%.3f m", octree.parameter);
        row(seed, "PCL octree x2 (best)", o, oc, text);
        worst[1].add(o, oc, seed);
        Score c = score(change, a.nearest(c2c.parameter)), cc = score(control, ac.nearest(c2c.parameter));
        std::snprintf(text, sizeof text, "%.3f m", c2c.parameter);
        row(seed, "C2C distance x2 (best)", c, cc, text);
        worst[2].add(c, cc, seed);
      }
      std::printf("     (%zu + %zu points, spacing %.3f m, density ratio %.2f, noise %.3f m, residual %.3f m; "
                  "removed %.1f m3, added %.1f m3)\n", change.dates[0].cloud.size(), change.dates[1].cloud.size(),
                  change.options.point_spacing,
                  double(change.dates[1].cloud.size()) / double(std::max<std::size_t>(1, change.dates[0].cloud.size())),
                  change.options.noise_sigma, change.options.registration_residual, change.intervals[0].removed_m3,
                  change.intervals[0].added_m3);
    }
    const char* names[3] = {"volchange", "PCL octree x2", "C2C distance x2"};
    std::printf("worst seed: %-16s %9s %9s %9s %9s %10s\n", "method", "precision", "F1 (seed)", "small rec", "outliers", "control");
    for (int m = 0; m < (anchors ? 3 : 1); ++m)
      std::printf("            %-16s %9.4f %6.4f (%d) %9.4f %9.4f %10.5f\n", names[m], worst[m].precision, worst[m].f1,
                  worst[m].f1_seed, worst[m].small_recall, worst[m].outliers, worst[m].control);
    const Worst& w = worst[0];
    const double f1_target = family == scene::Family::AirborneLidar ? 0.90 : 0.95;
    const bool holds = w.precision >= 0.98 && w.f1 >= f1_target && w.small_recall >= 0.90 && w.outliers <= 0.01 &&
                       w.control <= 0.0005;
    std::printf("targets (P >= 0.98, F1 >= %.2f, small objects' recall >= 0.90, outliers <= 1%%, control <= 0.05%%): %s\n",
                f1_target, holds ? "hold" : "DO NOT HOLD");
    all_hold = all_hold && holds;

    if (ablation) {
      using PR = HierarchicalOctreeComparator::PointRule;
      const Rule rules[] = {
          {"plane offset", [](HierarchicalOctreeComparator::Options& o) { o.disabled_rules |= unsigned(PR::PlaneOffset); }},
          {"column free-space evidence", [](HierarchicalOctreeComparator::Options& o) { o.disabled_rules |= unsigned(PR::ColumnEvidence); }},
          {"wall hiding evidence", [](HierarchicalOctreeComparator::Options& o) { o.disabled_rules |= unsigned(PR::WallHiding); }},
          {"hole test (max_hole_size 0)", [](HierarchicalOctreeComparator::Options& o) { o.max_hole_size = 0.0; }},
          {"displacement along the normal", [](HierarchicalOctreeComparator::Options& o) { o.displacement_reach = 0.0; }},
          {"displacement along the facing axis", [](HierarchicalOctreeComparator::Options& o) { o.disabled_rules |= unsigned(PR::FacingDisplacement); }},
          {"moving clutter", [](HierarchicalOctreeComparator::Options& o) { o.disabled_rules |= unsigned(PR::MovingClutter); }},
          {"under the other date's cover", [](HierarchicalOctreeComparator::Options& o) { o.disabled_rules |= unsigned(PR::UnderCover); }},
          {"outliers never change", [](HierarchicalOctreeComparator::Options& o) { o.disabled_rules |= unsigned(PR::Outliers); }},
          {"seen through", [](HierarchicalOctreeComparator::Options& o) { o.disabled_rules |= unsigned(PR::SeenThrough); }},
          {"crown cap", [](HierarchicalOctreeComparator::Options& o) { o.disabled_rules |= unsigned(PR::CrownCap); }},
          {"component filter", [](HierarchicalOctreeComparator::Options& o) { o.min_component = 1; }},
          {"component extent (0 m)", [](HierarchicalOctreeComparator::Options& o) { o.min_component_extent = 0.0; }},
      };
      std::printf("ablation (%s): each rule off in turn; worst / mean F1 and worst control flagged over the seeds\n",
                  scene::familyName(family));
      const auto summary = [&](const char* name, const HierarchicalOctreeComparator::Options& o) {
        double worst_f1 = 1.0, sum = 0.0, control = 0.0;
        for (std::size_t k = 0; k < changes.size(); ++k) {
          const double f = runVolchange(changes[k], o).accuracy.f1();
          worst_f1 = std::min(worst_f1, f);
          sum += f;
          control = std::max(control, runVolchange(controls[k], o).flaggedShare());
        }
        std::printf("  %-36s worst F1 %7.4f  mean F1 %7.4f  control %9.5f\n", name, worst_f1, sum / double(changes.size()), control);
      };
      summary("all rules (defaults)", detector_options);
      for (const Rule& r : rules) {
        HierarchicalOctreeComparator::Options o = detector_options;
        r.off(o);
        summary(r.name, o);
      }
    }
  }
  std::printf("\nevery family's targets hold: %s\n", all_hold ? "yes" : "NO");
  return all_hold ? 0 : 1;
}
