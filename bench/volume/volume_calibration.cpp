// volume_calibration: the volumes' 95% intervals against the analytic volumes. Every interval of the
// synthetic demolition series, for each seed and point spacing asked, measured as `volchange detect`
// measures a pair (comparePair, automatic options), and a no-change control per seed and spacing: the
// same date surveyed twice (two seeds' samplings, holes, outliers and registration residuals of one
// geometry), whose true volumes are 0. One row per volume (removed, added): truth, estimate, interval,
// inside or not; then the coverage and the median relative width (of the intervals whose truth > 0).
// --truth-voxels calibrates the volume stage alone (voxels of the truly changed points); --families adds
// the scene families' pairs and controls where the scene library has them.

#include <volchange/filters/changed_point_voxels.h>
#include <volchange/filters/pair_change.h>
#include <volchange/scene/demolition_scene.h>
// The scene families (yard, airborne LiDAR, earthworks, facade), where the scene library has them (CMake
// defines VOLCHANGE_HAVE_FAMILIES then).
#ifdef VOLCHANGE_HAVE_FAMILIES
#include <volchange/scene/family_scene.h>
#endif

#include <boost/program_options.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

using namespace volchange;

namespace {

template <typename T>
std::vector<T> listOf(const std::string& text) {
  std::vector<T> out;
  std::istringstream in(text);
  for (std::string item; std::getline(in, item, ',');) out.push_back(static_cast<T>(std::stod(item)));
  return out;
}

struct Tally {
  int rows = 0, inside = 0;
  std::vector<double> relative_widths;
  void add(double truth, const VolumeInterval& v) {
    ++rows;
    inside += v.contains(truth) ? 1 : 0;
    if (truth > 0.0) relative_widths.push_back((v.hi95() - v.lo95()) / truth);
  }
  double medianWidth() {
    if (relative_widths.empty()) return 0.0;
    std::sort(relative_widths.begin(), relative_widths.end());
    return relative_widths[relative_widths.size() / 2];
  }
};

/// The area a cloud covers, m2: its occupied 1 m ground cells (the no-change target is per 1,000 m2 surveyed).
double surveyedArea(const PointCloud& cloud) {
  std::set<std::pair<long, long>> cells;
  for (const auto& p : cloud.points) cells.emplace(std::lround(std::floor(p.x())), std::lround(std::floor(p.y())));
  return static_cast<double>(cells.size());
}

/// One family's worst seed: the volumes' relative errors, the intervals holding the truth, the controls.
struct FamilyTally {
  std::string name;
  double removed_error = 0.0, added_error = 0.0;  // worst |estimate - truth| / truth, truths > 0
  int removed_in = 0, added_in = 0, pairs = 0;
  double control_per_1000 = 0.0;  // worst (removed + added) / area * 1000
  int control_zero = 0, controls = 0;  // control volumes whose interval holds 0
  void change(double removed_truth, const VolumeInterval& removed, double added_truth, const VolumeInterval& added) {
    ++pairs;
    if (removed_truth > 0.0) removed_error = std::max(removed_error, std::abs(removed.volume_m3 - removed_truth) / removed_truth);
    if (added_truth > 0.0) added_error = std::max(added_error, std::abs(added.volume_m3 - added_truth) / added_truth);
    removed_in += removed.contains(removed_truth);
    added_in += added.contains(added_truth);
  }
  void control(const VolumeInterval& removed, const VolumeInterval& added, double area) {
    control_per_1000 = std::max(control_per_1000, 1000.0 * (removed.volume_m3 + added.volume_m3) / area);
    std::printf("      (control surveyed %.0f m2: %.2f m3 per 1,000 m2)\n", area,
                1000.0 * (removed.volume_m3 + added.volume_m3) / area);
    control_zero += removed.contains(0.0) + added.contains(0.0);
    controls += 2;
  }
  void print() const {
    std::printf("%-16s %8.1f%% %8.1f%% %5d/%-3d %5d/%-3d %10.2f %5d/%-3d\n", name.c_str(), 100.0 * removed_error,
                100.0 * added_error, removed_in, pairs, added_in, pairs, control_per_1000, control_zero, controls);
  }
};

}  // namespace

int main(int argc, char** argv) {
  namespace po = boost::program_options;
  std::string seeds_text = "1,2,3", spacings_text = "0.15,0.25,0.3";
  PairChangeOptions options;
  int dates = scene::kMaxDates;
  double scale = 1.0;
  po::options_description desc("volume_calibration options");
  desc.add_options()("help,h", "this help")
    ("seeds", po::value(&seeds_text)->default_value(seeds_text), "scene seeds, comma-separated")
    ("spacings", po::value(&spacings_text)->default_value(spacings_text), "point spacings, m, comma-separated")
    ("dates", po::value(&dates)->default_value(dates), "survey dates of each series")
    ("scale", po::value(&scale)->default_value(scale), "site scale")
    ("registration-residual", po::value(&options.volume.registration_residual)->default_value(0.0),
     "the volume's registration residual option, m (0 = the detector's estimate alone)")
    ("threads", po::value(&options.detection.threads)->default_value(0), "threads")
    ("grid-size", po::value(&options.volume.grid_size)->default_value(0.0), "the volume's ground cell, m (0 = automatic)")
    ("hole-fill-distance", po::value(&options.volume.hole_fill_distance)->default_value(options.volume.hole_fill_distance),
     "the volume's hole fill distance, m")
    ("leaf-size", po::value(&options.detection.leaf_size)->default_value(0.0), "the detector's leaf, m (0 = automatic)")
    ("disabled-rules", po::value(&options.detection.disabled_rules)->default_value(0),
     "detector PointRule bits switched off (a sum, e.g. 256: crown cap)")
    ("verbose", "each family pair's volume report and the 8 cells that carry the most volume")
    ("truth-voxels", "the volume stage alone: fed the voxels of the truly changed points, not the detector's")
#ifdef VOLCHANGE_HAVE_FAMILIES
    ("families", po::value<std::string>()->default_value(""),
     "also these scene families' pairs and no-change controls, comma-separated (yard, airborne_lidar, "
     "earthworks, facade; 'all'), seeds as --seeds; the family's own sensor and spacing")
#endif
    ;
  po::variables_map vm;
  po::store(po::parse_command_line(argc, argv, desc), vm);
  po::notify(vm);
  if (vm.count("help")) {
    std::cout << desc << "\n";
    return 0;
  }
  options.volume.threads = options.detection.threads;
  const bool truth_voxels = vm.count("truth-voxels") > 0;
  // The volumes of a pair as the tool measures them, or, with --truth-voxels, from the voxels (at the
  // detector's leaf) of the truly changed points, the detector's error estimates kept: the volume stage's
  // own calibration, whatever the detector misses or adds.
  const auto measure = [&](const PointCloud& reference, const PointCloud& target, const scene::IntervalTruth& t) {
    PairChange r = comparePair(reference, target, options);
    if (!truth_voxels) return r.volume;
    VolumeFromChangedVoxels volume;
    volume.setOptions(options.volume);
    volume.setReferenceCloud(reference);
    volume.setTargetCloud(target);
    volume.setChangedVoxels(voxelsOfChangedPoints(reference, t.reference_changed, target, t.target_changed,
                                                  r.detection.leaf_size));
    volume.setMeasuredErrors(measuredErrors(r.detection));
    return volume.compute();
  };
  Tally removed, added, controls, cumulative;
  std::vector<FamilyTally> by_family;
  std::printf("%-5s %-6s %-8s %-7s %10s %10s %10s %10s %6s %9s %8s\n", "seed", "space", "interval", "volume", "truth",
              "estimate", "lo95", "hi95", "inside", "reg_sig", "rel_wid");
  const auto row = [](std::uint32_t seed, double spacing, const std::string& interval, const char* what, double truth,
                      const VolumeInterval& v, double reg) {
    std::printf("%-5u %-6.2f %-8s %-7s %10.2f %10.2f %10.2f %10.2f %6s %9.4f %8.3f\n", seed, spacing, interval.c_str(),
                what, truth, v.volume_m3, v.lo95(), v.hi95(), v.contains(truth) ? "yes" : "NO", reg,
                truth > 0.0 ? (v.hi95() - v.lo95()) / truth : 0.0);
    std::fflush(stdout);
  };
  for (const double spacing : listOf<double>(spacings_text))
    for (const auto seed : listOf<std::uint32_t>(seeds_text)) {
      scene::SceneOptions scene_options;
      scene_options.seed = seed;
      scene_options.point_spacing = spacing;
      scene_options.dates = dates;
      scene_options.scale = scale;
      const scene::Series series = scene::generateDemolitionSeries(scene_options);
      if (by_family.empty()) by_family.push_back({"demolition"});
      std::vector<VolumeInterval> removed_so_far;
      double truth_so_far = 0.0;
      for (const scene::IntervalTruth& t : series.intervals) {
        const VolumeFromChangedVoxels::Summary v = measure(series.dates[t.from].cloud, series.dates[t.to].cloud, t);
        const std::string name = std::to_string(t.from) + "-" + std::to_string(t.to);
        row(seed, spacing, name, "removed", t.removed_m3, v.removed_interval, v.registration_sigma_m);
        row(seed, spacing, name, "added", t.added_m3, v.added_interval, v.registration_sigma_m);
        removed.add(t.removed_m3, v.removed_interval);
        added.add(t.added_m3, v.added_interval);
        by_family.front().change(t.removed_m3, v.removed_interval, t.added_m3, v.added_interval);
        removed_so_far.push_back(v.removed_interval);
        truth_so_far += t.removed_m3;
      }
      // The series' cumulative removal, its interval as volumes.json gives it.
      const VolumeInterval cumulative_interval = VolumeInterval::sum(removed_so_far);
      row(seed, spacing, "0-" + std::to_string(series.intervals.size()), "cum_rem", truth_so_far, cumulative_interval, 0.0);
      cumulative.add(truth_so_far, cumulative_interval);
      // The control: date 1 of this seed against date 1 of another seed (same geometry, new survey).
      scene::SceneOptions again = scene_options;
      again.seed = seed + 1000;
      again.dates = 2;
      const scene::Series other = scene::generateDemolitionSeries(again);
      if (truth_voxels) continue;  // nothing truly changed: no voxels
      const PairChange r = comparePair(series.dates[1].cloud, other.dates[1].cloud, options);
      row(seed, spacing, "1-1'", "removed", 0.0, r.volume.removed_interval, r.volume.registration_sigma_m);
      row(seed, spacing, "1-1'", "added", 0.0, r.volume.added_interval, r.volume.registration_sigma_m);
      controls.add(0.0, r.volume.removed_interval);
      controls.add(0.0, r.volume.added_interval);
      by_family.front().control(r.volume.removed_interval, r.volume.added_interval, surveyedArea(series.dates[1].cloud));
    }
#ifdef VOLCHANGE_HAVE_FAMILIES
  std::vector<scene::Family> families;
  for (std::istringstream in(vm["families"].as<std::string>()); !in.eof();) {
    std::string name;
    std::getline(in, name, ',');
    if (name == "all")
      for (int f = 0; f < scene::kFamilies; ++f) families.push_back(static_cast<scene::Family>(f));
    else if (!name.empty())
      families.push_back(scene::familyFromName(name));
  }
  for (const scene::Family family : families) {
    by_family.push_back({scene::familyName(family)});
    for (const auto seed : listOf<std::uint32_t>(seeds_text))
      for (const bool control : {false, true}) {
        if (control && truth_voxels) continue;
        scene::FamilyOptions family_options;
        family_options.seed = seed;
        family_options.no_change = control;
        const scene::Series pair = scene::generateFamilyPair(family, family_options);
        const scene::IntervalTruth& t = pair.intervals.front();
        const VolumeFromChangedVoxels::Summary v = measure(pair.dates[0].cloud, pair.dates[1].cloud, t);
        if (vm.count("verbose")) {
          std::printf("      %s\n", v.BriefReport().c_str());
          // The cells that carry the most volume: where a wrong volume comes from.
          std::vector<VolumeFromChangedVoxels::Cell> cells = v.cells;
          const auto carried = [](const VolumeFromChangedVoxels::Cell& c) { return c.removed_height + c.added_height; };
          std::sort(cells.begin(), cells.end(), [&](const auto& a, const auto& b) { return carried(a) > carried(b); });
          for (std::size_t c = 0; c < std::min<std::size_t>(cells.size(), 8); ++c)
            std::printf("        cell x %.2f y %.2f: reference %.3f%s target %.3f%s removed %.3f added %.3f sigma %.3f m\n",
                        v.origin.x() + (cells[c].ix + 0.5) * v.grid_size, v.origin.y() + (cells[c].iy + 0.5) * v.grid_size,
                        cells[c].reference_height, cells[c].reference_filled ? " (filled)" : "", cells[c].target_height,
                        cells[c].target_filled ? " (filled)" : "", cells[c].removed_height, cells[c].added_height,
                        cells[c].height_change_sigma);
        }
        const std::string name = std::string(scene::familyName(family)).substr(0, 6) + (control ? "'" : "");
        row(seed, pair.options.point_spacing, name, "removed", t.removed_m3, v.removed_interval, v.registration_sigma_m);
        row(seed, pair.options.point_spacing, name, "added", t.added_m3, v.added_interval, v.registration_sigma_m);
        (control ? controls : removed).add(t.removed_m3, v.removed_interval);
        (control ? controls : added).add(t.added_m3, v.added_interval);
        if (control) by_family.back().control(v.removed_interval, v.added_interval, surveyedArea(pair.dates[0].cloud));
        else by_family.back().change(t.removed_m3, v.removed_interval, t.added_m3, v.added_interval);
      }
  }
#endif
  std::printf("\nper family (worst seed): %-6s %9s %9s %9s %9s %10s %9s\n", "", "removed", "added", "rem in", "add in",
              "control", "0 inside");
  std::printf("%-16s %9s %9s %9s %9s %10s\n", "", "error", "error", "", "", "m3/1000m2");
  for (const FamilyTally& f : by_family) f.print();
  std::printf("removed: %d of %d intervals inside (%.3f), median relative width %.3f\n", removed.inside, removed.rows,
              removed.rows ? double(removed.inside) / removed.rows : 0.0, removed.medianWidth());
  std::printf("added:   %d of %d intervals inside (%.3f), median relative width %.3f\n", added.inside, added.rows,
              added.rows ? double(added.inside) / added.rows : 0.0, added.medianWidth());
  std::printf("no-change controls: %d of %d volumes' intervals hold 0\n", controls.inside, controls.rows);
  std::printf("cumulative removed over each series: %d of %d inside, median relative width %.3f\n", cumulative.inside,
              cumulative.rows, cumulative.medianWidth());
  const int all = removed.rows + added.rows + controls.rows, in = removed.inside + added.inside + controls.inside;  // per pair
  std::printf("all: %d of %d (%.3f) inside\n", in, all, all ? double(in) / all : 0.0);
  return 0;
}
