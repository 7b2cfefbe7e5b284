// volchange convert IN OUT: any supported cloud format to any other, global coordinates kept.

#include "command_line.h"

#include <volchange/common/cloud_io.h>
#include <volchange/common/error.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

namespace volchange::cli {

namespace {

int runConvert(const std::vector<std::string>& args) {
  return guarded("convert", [&] {
    po::options_description options("options");
    options.add_options()
        ("shift", po::value<std::string>()->default_value("auto"),
         "auto, none or X,Y,Z: the shift the points are held with in memory (float precision); the output "
         "always holds global coordinates")
        ("ascii", "write an ascii PLY instead of binary little endian (.ply outputs only)")
        ("las-scale", po::value<double>(),
         "LAS coordinate resolution in metres when the input is not LAS (.las/.laz outputs only; default 0.0001)")
        ("threads", po::value<int>()->default_value(0), "threads decoding a LAZ input (0: one per core)");
    po::variables_map vm;
    if (!parse("convert",
               "Converts IN to OUT, formats chosen by the files (PLY, LAS, LAZ, PCD, XYZ/TXT/CSV), with every field\n"
               "the output format can hold. OUT is written to a temporary file renamed into place when complete,\n"
               "so a failure never leaves a partial OUT.",
               options, {{"IN"}, {"OUT"}}, args, vm))
      return 0;
    const std::string in_path = vm["IN"].as<std::string>();
    const std::string out_path = vm["OUT"].as<std::string>();
    const CloudFormat out_format = formatFromExtension(out_path);
    if (out_format == CloudFormat::Unknown)
      throw FileError(out_path, "", "cannot tell the output format from the extension: use .ply, .las, .laz, .pcd, .xyz, .txt or .csv");
    WriteOptions write;
    if (vm.count("ascii")) {
      if (out_format != CloudFormat::Ply) throw po::error("--ascii applies to .ply outputs only");
      write.ply_encoding = WriteOptions::PlyEncoding::Ascii;
    }
    if (vm.count("las-scale")) {
      if (out_format != CloudFormat::Las && out_format != CloudFormat::Laz)
        throw po::error("--las-scale applies to .las and .laz outputs only");
      write.las_scale = vm["las-scale"].as<double>();
      if (!(write.las_scale > 0.0) || !std::isfinite(write.las_scale))
        throw po::error("--las-scale must be a positive number of metres");
    }
    ReadOptions read;
    read.shift = ShiftPolicy::parse(vm["shift"].as<std::string>());
    read.threads = vm["threads"].as<int>();

    const auto start = std::chrono::steady_clock::now();
    const PointCloud cloud = readCloud(in_path, read);
    for (const auto& w : cloud.source.warnings) std::cerr << "volchange convert: warning: " << in_path << ": " << w << "\n";
    writeCloud(out_path, cloud, write);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    char summary[64];
    std::snprintf(summary, sizeof summary, " in %.2f s", seconds);
    std::cerr << "volchange convert: " << in_path << " (" << cloudFormatName(detectFormat(in_path)) << ", "
              << cloud.size() << " points, " << cloud.fields.size() << " fields) -> " << out_path << " ("
              << cloudFormatName(out_format) << ")" << summary << "\n";
    return 0;
  });
}

}  // namespace

VOLCHANGE_COMMAND("convert", "convert a cloud between PLY, LAS, LAZ, PCD and XYZ/CSV, global coordinates kept", runConvert);

}  // namespace volchange::cli
