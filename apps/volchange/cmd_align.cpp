// volchange align REFERENCE TARGET -o ALIGNED: cloud-only registration of one date onto another that
// ignores what changed between them.

#include "command_line.h"

#include <volchange/common/cloud_io.h>
#include <volchange/common/error.h>
#include <volchange/registration/alignment_report.h>
#include <volchange/registration/change_robust_alignment.h>

#include <filesystem>
#include <iostream>

namespace volchange::cli {

namespace {

int runAlign(const std::vector<std::string>& args) {
  return guarded("align", [&] {
    po::options_description options("options");
    options.add_options()
        ("output,o", po::value<std::string>()->required(), "the aligned TARGET (all points and fields, in the "
         "reference's coordinates); format from the extension")
        ("transform", po::value<std::string>(), "where to write transform.json (default: transform.json beside "
         "the output)")
        ("model", po::value<std::string>()->default_value("rigid"), "rigid or similarity (similarity also "
         "estimates a scale: dates from separate photogrammetric blocks)")
        ("max-offset", po::value<double>()->default_value(0.0), "largest displacement expected between the "
         "dates, m (consumer GPS: ~15); 0 = unbounded. Bounds the global search and refuses clouds further apart")
        ("prefer-small-motion", "on a repetitive site (bay grid, parking rows, repeated windows) where two "
         "motions explain the scene about equally, take the smaller instead of refusing")
        ("initial", po::value<std::string>(), "a known target -> reference transform (a transform.json, e.g. "
         "from an earlier run): searched from, and between look-alike motions the nearer to it is taken")
        ("no-coarse", "skip the global stage: the dates are known to be within about a metre")
        ("no-change-detection", "rely on the robust loss alone, without the change detector's rounds")
        ("threads,j", po::value<int>()->default_value(0), "worker threads of every stage, 0 = all cores (the "
         "transform and its standard deviations are the same bits whatever the number)");
    po::variables_map vm;
    if (!parse("align",
               "Aligns TARGET onto REFERENCE: a global feature-based alignment for dates metres and degrees\n"
               "apart, then rounds of change detection and robust point-to-plane fitting on the space that did\n"
               "not change, until the transform stops moving. Writes the aligned cloud and transform.json.\n"
               "Refuses (exit 1) clouds that do not overlap, scenes too planar to fix every motion, and\n"
               "repetitive scenes where two different motions explain the data nearly equally (both named,\n"
               "with their scores; --prefer-small-motion, --max-offset or --initial decide).",
               options, {{"REFERENCE"}, {"TARGET"}}, args, vm))
      return 0;
    const std::string reference_path = vm["REFERENCE"].as<std::string>();
    const std::string target_path = vm["TARGET"].as<std::string>();
    const std::string output = vm["output"].as<std::string>();
    if (formatFromExtension(output) == CloudFormat::Unknown)
      throw FileError(output, "", "cannot tell the output format from the extension: use .ply, .las, .pcd, .xyz, .txt or .csv");
    const std::string transform_path =
        vm.count("transform") ? vm["transform"].as<std::string>()
                              : (std::filesystem::path(output).parent_path() / "transform.json").string();

    registration::AlignmentOptions opt;
    opt.model = registration::parseTransformModel(vm["model"].as<std::string>());
    opt.max_offset = vm["max-offset"].as<double>();
    if (!(opt.max_offset >= 0.0)) throw po::error("--max-offset must be >= 0");
    opt.coarse = !vm.count("no-coarse");
    opt.detect_change = !vm.count("no-change-detection");
    opt.prefer_small_motion = vm.count("prefer-small-motion") > 0;
    opt.threads = vm["threads"].as<int>();
    if (opt.threads < 0) throw po::error("--threads must be >= 0 (0: all cores)");
    if (vm.count("initial")) opt.initial = registration::readTransformJson(vm["initial"].as<std::string>());
    opt.progress = terminalProgress(showProgress(vm));

    const auto [reference, target] = readCloudPair(reference_path, target_path);
    for (const auto* c : {&reference, &target})
      for (const auto& w : c->source.warnings) std::cerr << "volchange align: warning: " << c->source.path << ": " << w << "\n";

    const registration::AlignmentResult result = registration::alignToReference(reference, target, opt);
    writeCloud(output, registration::applyAlignment(target, result));
    registration::writeTransformJson(transform_path, result);
    if (showProgress(vm)) std::cerr << result.FullReport();
    std::cout << result.BriefReport() << "\n";
    return 0;
  });
}

}  // namespace

VOLCHANGE_COMMAND("align", "align one date's cloud onto another's, ignoring what changed", runAlign);

}  // namespace volchange::cli
