// volchange detect REFERENCE TARGET -o OUTDIR: what changed between two dates, and how many cubic metres.

#include "command_line.h"
#include "detect_pair.h"

#include <volchange/common/cloud_io.h>
#include <volchange/common/error.h>
#include <volchange/common/geotiff.h>

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

namespace volchange::cli {

namespace {

/// Runs this process again from the start with glibc's malloc on transparent huge pages and one arena
/// for all threads, when the kernel gives huge pages only to memory that asks (THP "madvise", the usual
/// default; "always" needs no asking, "never" gives none) and nobody chose for malloc yet. A detection
/// allocates some hundreds of MB of short-lived buffers; on 4 kB pages their first touch costs a page
/// fault each: 18,000 (--threads 1) to 26,000 (--threads 2, the workers' arenas fault in their own
/// heaps) for a 500,000-point pair, 15-25% of the CPU. On huge pages in one arena: 2,600 to 2,900, the
/// peak memory 10% lower (the workers' buffers reuse the main thread's freed ones); a 5,000,000-point
/// pair: 464,000 -> 15,000 faults, CPU -23%. glibc reads these settings only at start, from
/// GLIBC_TUNABLES: set glibc.malloc.hugetlb yourself (0 or 1) to run without the restart. Not under
/// valgrind, whose tools would not follow the restart.
void restartWithHugePages() {
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (tunables && std::strstr(tunables, "glibc.malloc.hugetlb")) return;
  if (const char* preload = std::getenv("LD_PRELOAD"); preload && std::strstr(preload, "vgpreload")) return;
  std::string mode;
  std::getline(std::ifstream("/sys/kernel/mm/transparent_hugepage/enabled"), mode);
  if (mode.find("[madvise]") == std::string::npos) return;
  std::ifstream cmdline("/proc/self/cmdline", std::ios::binary);
  std::vector<std::string> args;
  for (std::string a; std::getline(cmdline, a, '\0');) args.push_back(a);
  if (args.empty()) return;
  std::string value = tunables ? tunables : "";
  for (const char* setting : {"glibc.malloc.hugetlb=1", "glibc.malloc.arena_max=1"}) {
    const std::string name(setting, std::strchr(setting, '=') + 1);  // a choice of the user's stays
    if (value.find(name) == std::string::npos) value += (value.empty() ? "" : ":") + std::string(setting);
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  if (setenv("GLIBC_TUNABLES", value.c_str(), 1) == 0) execv("/proc/self/exe", argv.data());
  // The restart failed: the run goes on as it is.
}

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
               "and the height-change raster height_change.tif / .csv (the clouds as .las or .laz with --format).\n"
               "The target is read in the reference's shift.",
               options, {{"REFERENCE", 1}, {"TARGET", 1}}, args, vm))
      return 0;
    const PairChangeOptions detect = detectOptionsFrom(vm);
    const std::string extension = cloudOutputExtension(vm);
    restartWithHugePages();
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
        detectPair(reference, target, detect, vm["output"].as<std::string>(), reference_path, target_path, started, extension);
    std::cout << r.detection.BriefReport() << "\n" << r.volume.BriefReport() << "\n";
    return 0;
  });
}

}  // namespace

VOLCHANGE_COMMAND("detect", "find what changed between two dates, and the volumes removed and added", runDetect);

}  // namespace volchange::cli
