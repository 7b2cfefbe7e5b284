// volchange accuracy CLOUD REFERENCE: point-to-plane distances of CLOUD to REFERENCE, their statistics,
// an error map and a histogram.

#include "command_line.h"

#include <volchange/common/cloud_io.h>
#include <volchange/common/error.h>
#include <volchange/registration/accuracy_report.h>
#include <volchange/registration/point_to_plane_accuracy.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

namespace volchange::cli {

namespace {

Bounds parseRegion(const std::string& text) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::size_t used = 0;
    double x = 0.0;
    try {
      x = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !std::isfinite(x))
      throw po::error("--region: '" + item + "' is not a number (expected xmin,ymin,zmin,xmax,ymax,zmax)");
    v.push_back(x);
  }
  if (v.size() != 6) throw po::error("--region needs six numbers: xmin,ymin,zmin,xmax,ymax,zmax");
  Bounds b;
  b.extend(Eigen::Vector3d(v[0], v[1], v[2]));
  b.min = Eigen::Vector3d(v[0], v[1], v[2]);
  b.max = Eigen::Vector3d(v[3], v[4], v[5]);
  if ((b.min.array() > b.max.array()).any()) throw po::error("--region: a minimum exceeds its maximum");
  return b;
}

int runAccuracy(const std::vector<std::string>& args) {
  return guarded("accuracy", [&] {
    po::options_description options("options");
    options.add_options()
        ("neighbours,n", po::value<int>()->default_value(12), "reference points per plane")
        ("icp", "remove the systematic offset first (a robust rigid fit of CLOUD onto REFERENCE)")
        ("region", po::value<std::string>(), "xmin,ymin,zmin,xmax,ymax,zmax: measure only CLOUD's points in "
         "this box (global coordinates), e.g. unchanged surfaces")
        ("output-dir,o", po::value<std::string>()->default_value("."), "folder for accuracy.json, error_map.ply "
         "and histogram.svg");
    po::variables_map vm;
    if (!parse("accuracy",
               "For every point of CLOUD, the distance to the plane of its N closest REFERENCE points. Prints\n"
               "mean, standard deviation, median, 95th percentile and RMS as JSON (signed and absolute), and\n"
               "writes them to accuracy.json with an error map (PLY, field `distance`, blue-white-red) and a\n"
               "histogram (SVG).",
               options, {{"CLOUD"}, {"REFERENCE"}}, args, vm))
      return 0;
    registration::PointToPlaneAccuracy accuracy;
    accuracy.options().neighbours = vm["neighbours"].as<int>();
    accuracy.options().remove_offset = vm.count("icp") > 0;
    if (vm.count("region")) accuracy.options().region = parseRegion(vm["region"].as<std::string>());
    accuracy.options().progress = terminalProgress(showProgress(vm));
    const std::string dir = vm["output-dir"].as<std::string>();
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (!std::filesystem::is_directory(dir)) throw FileError(dir, "", "cannot create the output folder");

    const auto [reference, cloud] = readCloudPair(vm["REFERENCE"].as<std::string>(), vm["CLOUD"].as<std::string>());
    accuracy.setInputCloud(cloud);
    accuracy.setReferenceCloud(reference);
    const auto summary = accuracy.compute();

    const std::string json = dir + "/accuracy.json";
    registration::writeAccuracyJson(json, summary);
    registration::writeErrorMap(dir + "/error_map.ply", cloud, accuracy.distances());
    registration::writeHistogramSvg(dir + "/histogram.svg", accuracy.distances(), summary);
    if (showProgress(vm)) std::cerr << summary.FullReport();
    std::ifstream in(json);
    std::cout << in.rdbuf();
    return 0;
  });
}

}  // namespace

VOLCHANGE_COMMAND("accuracy", "point-to-plane distances of a cloud to a reference: statistics, error map, histogram",
                  runAccuracy);

}  // namespace volchange::cli
