// volchange-make-scene: writes a synthetic demolition series with its exact truth (sample_data/README.md).
#include <volchange/common/error.h>
#include <volchange/scene/demolition_scene.h>

#include <boost/program_options.hpp>

#include <chrono>
#include <cstdio>
#include <iostream>

namespace po = boost::program_options;
using namespace volchange::scene;

namespace {

Eigen::Vector3d parseOrigin(const std::string& text) {
  Eigen::Vector3d v;
  char c1 = 0, c2 = 0, tail = 0;
  if (std::sscanf(text.c_str(), "%lf%c%lf%c%lf%c", &v.x(), &c1, &v.y(), &c2, &v.z(), &tail) != 5 || c1 != ',' ||
      c2 != ',')
    throw volchange::Error("--origin expects X,Y,Z (got '" + text + "')");
  return v;
}

int run(int argc, char** argv) {
  SceneOptions o;
  std::string out, origin, format = "las";
  std::size_t pair_points = 0;
  int pair_interval = 1;
  po::options_description options(
      "volchange-make-scene --out DIR [options]\n"
      "Writes a synthetic UAV survey series of a building being demolished: DIR/manifest.csv, one cloud per\n"
      "date, DIR/truth.json (analytic removed/added volumes per interval) and per-point change labels in\n"
      "DIR/truth/. See sample_data/README.md.\n\nOptions");
  options.add_options()
      ("help,h", "print this help")
      ("out,o", po::value(&out), "output folder (created)")
      ("seed", po::value(&o.seed)->default_value(o.seed), "random seed: the same seed gives the same files")
      ("dates", po::value(&o.dates)->default_value(o.dates), "survey dates, 2..6")
      ("spacing", po::value(&o.point_spacing)->default_value(o.point_spacing), "mean point spacing, m")
      ("scale", po::value(&o.scale)->default_value(o.scale), "site size factor (1: about 80 m x 70 m)")
      ("noise", po::value(&o.noise_sigma)->default_value(o.noise_sigma), "Gaussian noise along the normal, m")
      ("holes", po::value(&o.hole_fraction)->default_value(o.hole_fraction), "occlusion-hole area fraction per date")
      ("outliers", po::value(&o.outlier_fraction)->default_value(o.outlier_fraction), "outlier fraction of points")
      ("residual", po::value(&o.registration_residual)->default_value(o.registration_residual),
       "per-date misregistration, m (the first date has none)")
      ("facade-density", po::value(&o.facade_density)->default_value(o.facade_density),
       "facade point density relative to roofs")
      ("crown-sway", po::value(&o.crown_sway)->default_value(o.crown_sway), "wind sway of tree crowns, m")
      ("no-vegetation", "leave the trees out")
      ("quiet,q", "no progress on stderr")
      ("origin", po::value(&origin), "site origin X,Y,Z (default 512000,5403000,120)")
      ("first-date", po::value(&o.first_date)->default_value(o.first_date), "first survey date, yyyy-mm-dd")
      ("format", po::value(&format)->default_value(format), "cloud format: las or ply")
      ("pair-points", po::value(&pair_points),
       "write just one pair of dates with about this many points per cloud (--spacing, --dates ignored)")
      ("pair-interval", po::value(&pair_interval)->default_value(pair_interval), "which interval --pair-points writes, 0..4");
  po::variables_map vm;
  po::store(po::parse_command_line(argc, argv, options), vm);
  if (vm.count("help")) {
    std::cout << options << "\n";
    return 0;
  }
  po::notify(vm);
  if (out.empty()) throw po::error("--out is required");
  if (format != "las" && format != "ply") throw po::error("--format must be las or ply");
  if (vm.count("no-vegetation")) o.vegetation = false;
  if (!origin.empty()) o.origin = parseOrigin(origin);
  o.progress = volchange::terminalProgress(!vm.count("quiet"));

  const auto start = std::chrono::steady_clock::now();
  const Series series = pair_points ? generateDemolitionPair(o, pair_points, pair_interval) : generateDemolitionSeries(o);
  const double generated = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  writeSeries(series, out, format);
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (std::size_t i = 0; i < series.dates.size(); ++i)
    std::printf("%s  %9zu points\n", series.dates[i].date.c_str(), series.dates[i].cloud.size());
  std::printf("%-23s %5s %12s %12s %10s %10s\n", "interval", "days", "removed_m3", "added_m3", "ref_chg", "tgt_chg");
  for (const IntervalTruth& t : series.intervals) {
    std::size_t rc = 0, tc = 0;
    for (auto x : t.reference_changed) rc += x;
    for (auto x : t.target_changed) tc += x;
    const std::string name = series.dates[t.from].date + " > " + series.dates[t.to].date;
    std::printf("%-23s %5d %12.3f %12.3f %10zu %10zu\n", name.c_str(), t.days, t.removed_m3, t.added_m3, rc, tc);
  }
  std::printf("spacing %.4f m, tau %.3f m; generated in %.2f s, written in %.2f s to %s\n",
              series.options.point_spacing, series.intervals.empty() ? 0.0 : series.intervals[0].tau, generated,
              total - generated, out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const po::error& e) {
    std::cerr << "volchange-make-scene: error: " << e.what() << " (see --help)\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "volchange-make-scene: error: " << e.what() << "\n";
    return 1;
  }
}
