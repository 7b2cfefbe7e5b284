// volchange series MANIFEST -o OUTDIR: `volchange detect` on every consecutive pair of a survey series,
// then the series' volume table, chart, combined change cloud and its renderings.

#include "command_line.h"
#include "detect_pair.h"
#include "series_manifest.h"
#include "series_render.h"
#include "series_report.h"

#include <volchange/common/cloud_io.h>
#include <volchange/common/error.h>
#include <volchange/common/geotiff.h>
#include <volchange/registration/alignment_report.h>
#include <volchange/registration/change_robust_alignment.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>

namespace volchange::cli {

namespace {

/// The series' finest leaf from its pairs' automatic ones: the lower median, so that one pair's odd level does
/// not move the series and a tie goes to the finer (sharper) leaf.
double seriesLeafSize(const std::vector<IntervalVolume>& volumes) {
  std::vector<double> leaves;
  for (const auto& v : volumes) leaves.push_back(v.leaf_size_m);
  std::sort(leaves.begin(), leaves.end());
  return leaves[(leaves.size() - 1) / 2];
}

/// Leaves of one depth level differ only by their pairs' bounding cubes; a level apart they differ by 2.
bool onSameDepthLevel(double a, double b) { return std::max(a, b) <= std::sqrt(2.0) * std::min(a, b); }

int runSeries(const std::vector<std::string>& args) {
  return guarded("series", [&] {
    po::options_description options("options");
    options.add_options()("output,o", po::value<std::string>()->required(), "output folder (created if needed)")
      ("align", "align every date onto the first before detection, ignoring what changed (as `volchange align`);"
       " each date's transform goes to OUTDIR/alignment/DATE.transform.json");
    addDetectOptions(options);
    po::variables_map vm;
    if (!parse("series",
               "Runs `volchange detect` on each consecutive pair of dates of MANIFEST (a CSV with the header\n"
               "'date,path': ISO dates, cloud paths relative to the manifest, any supported format), every date\n"
               "read with the first date's shift, one folder per pair (FROM_TO/). Then writes volumes.csv,\n"
               "volumes.json, volumes.svg (cumulative removed volume and daily rate), changes_by_date.ply\n"
               "(every change point, global coordinates, coloured by interval) with changes_top.png and\n"
               "changes_oblique.png, and prints the per-interval table. With --align, each date is first aligned\n"
               "onto the first date (for clouds each georeferenced on its own, e.g. by the drone's GPS alone).\n"
               "Without --depth and --leaf-size, every interval is measured at one finest leaf, so that the\n"
               "intervals and their rates per day compare: the series' leaf is the lower median of the pairs'\n"
               "automatic leaves, and a pair whose own leaf is a depth level away (ratio over sqrt 2) is run\n"
               "again at it, its folder and its row replaced; volumes.json records each interval's leaf_size_m\n"
               "and the series' leaf_size_m.",
               options, {{"MANIFEST"}}, args, vm))
      return 0;
    const std::vector<SurveyEntry> entries = readManifest(vm["MANIFEST"].as<std::string>());
    const PairChangeOptions detect = detectOptionsFrom(vm);
    const std::string extension = cloudOutputExtension(vm);
    loadGeoTiffWriterInBackground();  // GDAL's libraries load while the clouds are read and compared
    const bool verbose = showProgress(vm);
    const std::filesystem::path outdir(vm["output"].as<std::string>());
    std::error_code ec;
    std::filesystem::create_directories(outdir, ec);
    if (ec) throw FileError(outdir.string(), "", "cannot create the output folder: " + ec.message());

    auto read = [&](const SurveyEntry& e, const ReadOptions& o) {
      PointCloud c = readCloud(e.path, o);
      for (const auto& w : c.source.warnings) std::cerr << "volchange series: warning: " << e.path << ": " << w << "\n";
      if (c.empty()) throw FileError(e.path, "", "the cloud of " + e.date + " holds no points");
      return c;
    };
    PointCloud reference = read(entries[0], ReadOptions{});
    ReadOptions same_shift;
    same_shift.shift = ShiftPolicy::fixed(reference.shift);
    const Eigen::Vector3d series_shift = reference.shift;
    const bool align = vm.count("align") > 0;
    const PointCloud first = align ? reference : PointCloud{};
    const auto transformPath = [&](const SurveyEntry& e) { return outdir / "alignment" / (e.date + ".transform.json"); };
    const auto alignToFirst = [&](const SurveyEntry& e, PointCloud cloud) {
      if (!align) return cloud;
      registration::AlignmentOptions alignment;
      alignment.progress = detect.detection.progress;
      const registration::AlignmentResult result = registration::alignToReference(first, cloud, alignment);
      if (verbose) std::cerr << "volchange series: " << e.date << " aligned: " << result.BriefReport() << "\n";
      std::filesystem::create_directories(outdir / "alignment");
      registration::writeTransformJson(transformPath(e).string(), result);
      return registration::applyAlignment(cloud, result);
    };

    // One interval as `volchange detect` measures it: its folder, its row, its change points.
    std::vector<IntervalVolume> volumes(entries.size() - 1);
    std::vector<PointCloud> interval_changes(entries.size() - 1);
    std::vector<std::string> labels;
    const auto measure = [&](std::size_t i, const PointCloud& from_cloud, const PointCloud& to_cloud,
                             const PairChangeOptions& options) {
      const SurveyEntry &from = entries[i - 1], &to = entries[i];
      const PairChange r = detectPair(from_cloud, to_cloud, options, (outdir / (from.date + "_" + to.date)).string(),
                                      from.path, to.path, std::chrono::steady_clock::now(), extension);
      if (verbose) std::cerr << r.detection.BriefReport() << "\n" << r.volume.BriefReport() << "\n";
      IntervalVolume& v = volumes[i - 1];
      v.from = from.date;
      v.to = to.date;
      v.days = to.day - from.day;
      v.removed_m3 = r.volume.removed_m3;
      v.added_m3 = r.volume.added_m3;
      v.removed_m3_per_day = v.removed_m3 / v.days;
      v.leaf_size_m = r.detection.leaf_size;
      v.removed = r.volume.removed_interval;
      v.added = r.volume.added_interval;
      PointCloud& changes = interval_changes[i - 1];
      changes = PointCloud{};
      appendChanges(changes, from_cloud, r.reference_changed, static_cast<int>(i), -1);
      appendChanges(changes, to_cloud, r.target_changed, static_cast<int>(i), +1);
    };
    for (std::size_t i = 1; i < entries.size(); ++i) {
      if (verbose) std::cerr << "volchange series: " << entries[i - 1].date << " -> " << entries[i].date << "\n";
      PointCloud target = alignToFirst(entries[i], read(entries[i], same_shift));
      measure(i, reference, target, detect);
      labels.push_back(entries[i - 1].date + " -> " + entries[i].date);
      reference = std::move(target);
    }
    reference = PointCloud{};

    // Automatic depths are chosen pair by pair and can land a level apart when the point density sits near
    // the detector's bar: such intervals (and the rate per day) would not be comparable. The pairs off the
    // series' level are measured again at its leaf, re-read from their paths so that two clouds are held.
    double series_leaf = detect.detection.leaf_size;
    if (detect.detection.depth == 0 && detect.detection.leaf_size == 0.0) {
      series_leaf = seriesLeafSize(volumes);
      PairChangeOptions at_series_leaf = detect;
      at_series_leaf.detection.leaf_size = series_leaf;
      const auto readDate = [&](std::size_t k) {
        PointCloud c = read(entries[k], same_shift);
        if (!align || k == 0) return c;
        return registration::applyTransform(c, registration::readTransformJson(transformPath(entries[k]).string()),
                                            series_shift);
      };
      for (std::size_t i = 1; i < entries.size(); ++i) {
        const double own_leaf = volumes[i - 1].leaf_size_m;
        if (onSameDepthLevel(own_leaf, series_leaf)) continue;
        if (verbose)
          std::cerr << "volchange series: " << labels[i - 1] << " measured again at the series' " << series_leaf
                    << " m leaf (its own: " << own_leaf << " m)\n";
        measure(i, readDate(i - 1), readDate(i), at_series_leaf);
      }
    }
    double cumulative = 0.0;
    std::vector<VolumeInterval> removed_so_far;
    PointCloud changes;
    for (std::size_t i = 0; i < volumes.size(); ++i) {
      cumulative += volumes[i].removed_m3;
      volumes[i].cumulative_removed_m3 = cumulative;
      removed_so_far.push_back(volumes[i].removed);
      volumes[i].cumulative_removed = VolumeInterval::sum(removed_so_far);
      appendChangePoints(changes, interval_changes[i]);
    }
    writeVolumesCsv((outdir / "volumes.csv").string(), volumes);
    writeVolumesJson((outdir / "volumes.json").string(), volumes, series_leaf);
    writeVolumesSvg((outdir / "volumes.svg").string(), volumes);
    writeCloud((outdir / ("changes_by_date." + extension)).string(), changes);
    renderChanges(changes, labels, (outdir / "changes_top.png").string(), (outdir / "changes_oblique.png").string());
    std::cout << volumesTable(volumes) << "outputs in " << outdir.string() << "\n";
    return 0;
  });
}

}  // namespace

VOLCHANGE_COMMAND("series", "detect and measure the change over a series of survey dates", runSeries);

}  // namespace volchange::cli
