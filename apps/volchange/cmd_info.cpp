// volchange info FILE: what a cloud file holds, as JSON on stdout.

#include "command_line.h"

#include <volchange/common/cloud_io.h>
#include <volchange/common/las_io.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>

namespace volchange::cli {

namespace {

// Global coordinates come from float local ones: digits beyond a micrometre are float noise.
nlohmann::json coordinates(const Eigen::Vector3d& v) {
  nlohmann::json a = nlohmann::json::array();
  for (int k = 0; k < 3; ++k) a.push_back(std::round(v[k] * 1e6) / 1e6);
  return a;
}

template <typename T>
T load(const std::vector<std::uint8_t>& d, std::size_t at) {
  T v{};
  if (at + sizeof v <= d.size()) std::memcpy(&v, d.data() + at, sizeof v);  // LAS is little-endian, as are hosts
  return v;
}

/// The VLRs and EVLRs as stored, and what volchange knows of them: the LAZ compression (laszip VLR),
/// a COPC file's octree (its copc info VLR and hierarchy EVLR).
nlohmann::json describeRecords(const LasLayout& las) {
  nlohmann::json records = nlohmann::json::array();
  for (const LasVlr& v : las.vlrs) {
    nlohmann::json r = {{"user_id", v.user_id}, {"record_id", v.record_id}, {"description", v.description},
                        {"bytes", v.data.size()}, {"extended", v.extended}};
    const auto& d = v.data;
    if (v.user_id == "laszip encoded" && v.record_id == 22204 && d.size() >= 34) {
      nlohmann::json items = nlohmann::json::array();
      for (std::size_t i = 0, n = load<std::uint16_t>(d, 32); i < n; ++i)
        items.push_back({{"type", load<std::uint16_t>(d, 34 + 6 * i)},
                         {"size", load<std::uint16_t>(d, 36 + 6 * i)},
                         {"version", load<std::uint16_t>(d, 38 + 6 * i)}});
      const std::uint32_t chunk = load<std::uint32_t>(d, 12);
      r["laszip"] = {{"compressor", load<std::uint16_t>(d, 0)},
                     {"chunk_size", chunk == 0xFFFFFFFFu ? nlohmann::json("variable") : nlohmann::json(chunk)},
                     {"items", items}};
    }
    if (v.user_id == "copc" && v.record_id == 1 && !v.extended && d.size() >= 160)
      r["copc_info"] = {{"center", {load<double>(d, 0), load<double>(d, 8), load<double>(d, 16)}},
                        {"halfsize", load<double>(d, 24)},
                        {"spacing", load<double>(d, 32)},
                        {"root_hierarchy_offset", load<std::uint64_t>(d, 40)},
                        {"root_hierarchy_size", load<std::uint64_t>(d, 48)},
                        {"gps_time", {load<double>(d, 56), load<double>(d, 64)}}};
    if (v.user_id == "copc" && v.record_id == 1000) {
      // Hierarchy pages: 32-byte entries (depth, x, y, z, offset, byte size, point count).
      std::size_t nodes = 0, pages = 0;
      std::int64_t points = 0;
      int depth = 0;
      for (std::size_t at = 0; at + 32 <= d.size(); at += 32) {
        const std::int32_t count = load<std::int32_t>(d, at + 28);
        if (count == -1) {
          ++pages;
          continue;
        }
        ++nodes;
        points += count;
        depth = std::max(depth, load<std::int32_t>(d, at));
      }
      r["copc_hierarchy"] = {{"nodes", nodes}, {"child_pages", pages}, {"points", points}, {"max_depth", depth}};
    }
    records.push_back(std::move(r));
  }
  return records;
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
                {"vlr_count", las->vlrs.size()},
                {"records", describeRecords(*las)}};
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
               "Reads FILE (PLY, LAS, LAZ, PCD, XYZ/TXT/CSV) and prints as JSON on stdout: format, version,\n"
               "point count, bounds in global coordinates, fields and their types, the shift, what the reader\n"
               "skipped or repaired, and for LAS/LAZ its records (the LAZ compression, a COPC file's octree).\n"
               "Exits 1 with a one-line message when the file cannot be read.",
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
