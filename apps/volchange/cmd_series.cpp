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

#include <filesystem>
#include <iostream>

namespace volchange::cli {

namespace {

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
               "onto the first date (for clouds each georeferenced on its own, e.g. by the drone's GPS alone).",
               options, {{"MANIFEST"}}, args, vm))
      return 0;
    const std::vector<SurveyEntry> entries = readManifest(vm["MANIFEST"].as<std::string>());
    const PairChangeOptions detect = detectOptionsFrom(vm);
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
    const bool align = vm.count("align") > 0;
    const PointCloud first = align ? reference : PointCloud{};
    const auto alignToFirst = [&](const SurveyEntry& e, PointCloud cloud) {
      if (!align) return cloud;
      registration::AlignmentOptions alignment;
      alignment.progress = detect.detection.progress;
      const registration::AlignmentResult result = registration::alignToReference(first, cloud, alignment);
      if (verbose) std::cerr << "volchange series: " << e.date << " aligned: " << result.BriefReport() << "\n";
      std::filesystem::create_directories(outdir / "alignment");
      registration::writeTransformJson((outdir / "alignment" / (e.date + ".transform.json")).string(), result);
      return registration::applyAlignment(cloud, result);
    };

    std::vector<IntervalVolume> volumes;
    std::vector<std::string> labels;
    PointCloud changes;
    double cumulative = 0.0;
    for (std::size_t i = 1; i < entries.size(); ++i) {
      const SurveyEntry &from = entries[i - 1], &to = entries[i];
      if (verbose) std::cerr << "volchange series: " << from.date << " -> " << to.date << "\n";
      PointCloud target = alignToFirst(to, read(to, same_shift));
      const PairChange r = detectPair(reference, target, detect, (outdir / (from.date + "_" + to.date)).string(),
                                      from.path, to.path);
      if (verbose) std::cerr << r.detection.BriefReport() << "\n" << r.volume.BriefReport() << "\n";
      IntervalVolume v;
      v.from = from.date;
      v.to = to.date;
      v.days = to.day - from.day;
      v.removed_m3 = r.volume.removed_m3;
      v.added_m3 = r.volume.added_m3;
      cumulative += v.removed_m3;
      v.cumulative_removed_m3 = cumulative;
      v.removed_m3_per_day = v.removed_m3 / v.days;
      volumes.push_back(v);
      labels.push_back(from.date + " -> " + to.date);
      const int interval = static_cast<int>(i);
      appendChanges(changes, reference, r.reference_changed, interval, -1);
      appendChanges(changes, target, r.target_changed, interval, +1);
      reference = std::move(target);
    }
    writeVolumesCsv((outdir / "volumes.csv").string(), volumes);
    writeVolumesJson((outdir / "volumes.json").string(), volumes);
    writeVolumesSvg((outdir / "volumes.svg").string(), volumes);
    writeCloud((outdir / "changes_by_date.ply").string(), changes);
    renderChanges(changes, labels, (outdir / "changes_top.png").string(), (outdir / "changes_oblique.png").string());
    std::cout << volumesTable(volumes) << "outputs in " << outdir.string() << "\n";
    return 0;
  });
}

}  // namespace

VOLCHANGE_COMMAND("series", "detect and measure the change over a series of survey dates", runSeries);

}  // namespace volchange::cli
