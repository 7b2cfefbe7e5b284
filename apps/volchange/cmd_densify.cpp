// volchange densify: a dense cloud (PLY) from a COLMAP text model and its images.

#include "command_line.h"

#include <volchange/common/progress.h>
#include <volchange/dense/densify.h>

#include <iostream>

namespace volchange::cli {
namespace {

int runDensify(const std::vector<std::string>& args) {
  return guarded("densify", [&] {
    const dense::DensifyOptions defaults;
    po::options_description options("options");
    options.add_options()
        ("output,o", po::value<std::string>()->required(), "the dense cloud (binary PLY: x y z in double, nx ny nz, "
         "red green blue, scalar_views)")
        ("max-image-size", po::value<int>()->default_value(defaults.max_image_size),
         "longer image side in pixels the images are downscaled to (0: original size); time grows with its square")
        ("threads,j", po::value<int>()->default_value(0), "threads (0: one per core); the result is the same for any count")
        ("depth-dir", po::value<std::string>(), "where depth maps are kept between runs (default: OUT's folder/depth)")
        ("no-cache", "neither read nor keep depth maps");
    po::variables_map vm;
    if (!parse("densify",
               "A dense cloud from the registered images of SPARSE_DIR (a COLMAP text model: cameras.txt,\n"
               "images.txt, points3D.txt, which may have no point) whose images are in IMAGES_DIR: multi-view\n"
               "PatchMatch stereo per image, a geometric check across views, fusion. Depth maps are cached so\n"
               "that a rerun redoes only the images whose inputs changed.",
               options, {{"SPARSE_DIR"}, {"IMAGES_DIR"}}, args, vm))
      return 0;
    dense::DensifyOptions o;
    o.max_image_size = vm["max-image-size"].as<int>();
    o.threads = vm["threads"].as<int>();
    if (vm.count("depth-dir")) o.depth_cache_dir = vm["depth-dir"].as<std::string>();
    o.use_depth_cache = vm.count("no-cache") == 0;
    std::string error;
    if (!o.IsValid(&error)) throw po::error(error);
    const auto summary = dense::densify(vm["SPARSE_DIR"].as<std::string>(), vm["IMAGES_DIR"].as<std::string>(),
                                        vm["output"].as<std::string>(), o, terminalProgress(showProgress(vm)));
    if (showProgress(vm)) std::cerr << summary.FullReport();
    std::cout << summary.BriefReport() << "\n";
    return 0;
  });
}

}  // namespace

VOLCHANGE_COMMAND("densify", "a dense coloured cloud from a COLMAP text model and its images (PatchMatch stereo)",
                  runDensify);

}  // namespace volchange::cli
