// volchange detect REFERENCE TARGET -o OUTDIR: what changed between two dates, and how many cubic metres.

#include "command_line.h"
#include "detect_pair.h"

#include <volchange/common/cloud_io.h>
#include <volchange/common/error.h>
#include <volchange/common/geotiff.h>

#include <chrono>
#include <iostream>

namespace volchange::cli {

namespace {

int runDetect(const std::vector<std::string>& args) {
  return guarded("detect", [&] {
    const auto started = std::chrono::steady_clock::now();
    po::options_description options("options");
    options.add_options()("output,o", po::value<std::string>()->required(), "output folder (created)");
    addDetectOptions(options);
    po::variables_map vm;
    if (!parse("detect",
               "Finds what changed between two survey dates (hierarchical density comparison on an octree) and\n"
               "how many cubic metres were removed and added. Writes OUTDIR/reference.ply and target.ply (every\n"
               "point with scalar_changed and scalar_change_score), changed_voxels.ply, changes.json, report.txt\n"
               "and the height-change raster height_change.tif / .csv. The target is read in the reference's shift.",
               options, {{"REFERENCE", 1}, {"TARGET", 1}}, args, vm))
      return 0;
    const PairChangeOptions detect = detectOptionsFrom(vm);
    // GDAL's libraries load while the clouds are read, from the reference's first point on: the target's
    // reader thread is running by then. dlopen holds the loader's lock for all of its ~0.1 s and
    // pthread_create waits for that lock, so loading from the start held the target's read back.
    ReadOptions read;
    read.on_shift_chosen = [](const Eigen::Vector3d&) { loadGeoTiffWriterInBackground(); };
    const std::string reference_path = vm["REFERENCE"].as<std::string>();
    const std::string target_path = vm["TARGET"].as<std::string>();
    const auto [reference, target] = readCloudPair(reference_path, target_path, read, detect.detection.threads);
    if (reference.empty()) throw FileError(reference_path, "", "the cloud holds no point");
    if (target.empty()) throw FileError(target_path, "", "the cloud holds no point");
    for (const PointCloud* c : {&reference, &target})
      for (const auto& w : c->source.warnings) std::cerr << "volchange detect: warning: " << c->source.path << ": " << w << "\n";

    const PairChange r =
        detectPair(reference, target, detect, vm["output"].as<std::string>(), reference_path, target_path, started);
    std::cout << r.detection.BriefReport() << "\n" << r.volume.BriefReport() << "\n";
    return 0;
  });
}

}  // namespace

VOLCHANGE_COMMAND("detect", "find what changed between two dates, and the volumes removed and added", runDetect);

}  // namespace volchange::cli
