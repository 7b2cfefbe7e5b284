// volchange info FILE: what a cloud file holds, as JSON on stdout.

#include "command_line.h"

#include <volchange/common/cloud_io.h>
#include <volchange/common/las_io.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <iostream>

namespace volchange::cli {

namespace {

// Global coordinates come from float local ones: digits beyond a micrometre are float noise.
nlohmann::json coordinates(const Eigen::Vector3d& v) {
  nlohmann::json a = nlohmann::json::array();
  for (int k = 0; k < 3; ++k) a.push_back(std::round(v[k] * 1e6) / 1e6);
  return a;
}

nlohmann::json describe(const std::string& path, const PointCloud& cloud) {
  nlohmann::json j;
  j["file"] = path;
  j["format"] = cloudFormatName(detectFormat(path));
  j["version"] = cloud.source.version;
  j["point_count"] = cloud.size();
  const Bounds b = cloud.bounds();
  j["bounds"] = b.empty ? nlohmann::json(nullptr) : nlohmann::json{{"min", coordinates(b.min)}, {"max", coordinates(b.max)}};
  j["fields"] = nlohmann::json::array();
  for (const auto& f : cloud.fields) j["fields"].push_back({{"name", f.name}, {"type", fieldTypeName(f.type)}});
  j["shift"] = coordinates(cloud.shift);
  j["double_coordinates"] = cloud.source.double_coordinates;
  j["warnings"] = cloud.source.warnings;
  if (const auto& las = cloud.source.las) {
    j["las"] = {{"version", std::to_string(las->version_major) + "." + std::to_string(las->version_minor)},
                {"point_format", las->point_format},
                {"scale", {las->scale.x(), las->scale.y(), las->scale.z()}},
                {"offset", {las->offset.x(), las->offset.y(), las->offset.z()}},
                {"vlr_count", las->vlrs.size()}};
  }
  return j;
}

int runInfo(const std::vector<std::string>& args) {
  return guarded("info", [&] {
    po::options_description options("options");
    options.add_options()("shift", po::value<std::string>()->default_value("auto"),
                          "auto, none or X,Y,Z: the shift the points are read with (shown in the output)");
    po::variables_map vm;
    if (!parse("info",
               "Reads FILE (PLY, LAS, PCD, XYZ/TXT/CSV) and prints as JSON on stdout: format, version, point\n"
               "count, bounds in global coordinates, fields and their types, the shift, and what the reader\n"
               "skipped or repaired. Exits 1 with a one-line message when the file cannot be read.",
               options, {{"FILE"}}, args, vm))
      return 0;
    const std::string path = vm["FILE"].as<std::string>();
    ReadOptions read;
    read.shift = ShiftPolicy::parse(vm["shift"].as<std::string>());
    const PointCloud cloud = readCloud(path, read);
    std::cout << describe(path, cloud).dump(2) << "\n";
    return 0;
  });
}

}  // namespace

VOLCHANGE_COMMAND("info", "print what a cloud file holds (format, points, bounds, fields) as JSON", runInfo);

}  // namespace volchange::cli
