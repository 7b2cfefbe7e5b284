// volchange series MANIFEST -o OUTDIR: `volchange detect` on every consecutive pair of a survey series,
// then the series' volume table, chart, combined change cloud and its renderings.

#include "command_line.h"
#include "series_pipeline.h"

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
               "onto the first date (for clouds each georeferenced on its own, e.g. by the drone's GPS alone).\n"
               "Without --depth and --leaf-size, every interval is measured at one finest leaf, so that the\n"
               "intervals and their rates per day compare: the series' leaf is the lower median of the pairs'\n"
               "automatic leaves, and a pair whose own leaf is a depth level away (ratio over sqrt 2) is run\n"
               "again at it, its folder and its row replaced; volumes.json records each interval's leaf_size_m\n"
               "and the series' leaf_size_m.",
               options, {{"MANIFEST"}}, args, vm))
      return 0;
    const std::vector<SurveyEntry> entries = readManifest(vm["MANIFEST"].as<std::string>());
    SeriesSettings settings;
    settings.detect = detectOptionsFrom(vm);
    settings.cloud_extension = cloudOutputExtension(vm);
    settings.align = vm.count("align") > 0;
    settings.verbose = showProgress(vm);
    const std::string outdir = vm["output"].as<std::string>();
    std::cout << volumesTable(runSeriesPipeline(entries, settings, outdir)) << "outputs in " << outdir << "\n";
    return 0;
  });
}

}  // namespace

VOLCHANGE_COMMAND("series", "detect and measure the change over a series of survey dates", runSeries);

}  // namespace volchange::cli
