// The loader of the GDAL module (libvolchange_gdal.so) behind writeGeoTiff.

#include <volchange/common/geotiff.h>

#include <volchange/common/atomic_file.h>
#include <volchange/common/error.h>

#include <dlfcn.h>

#include <cstddef>
#include <cstdlib>
#include <filesystem>
#include <future>
#include <mutex>

namespace volchange {

namespace {

namespace fs = std::filesystem;

using InitFunction = void (*)();
using WriteFunction = int (*)(const char* path, int width, int height, const double* geotransform, float nodata,
                              const char* description, const float* values, char* error, std::size_t error_size);

constexpr const char* kModuleName = "libvolchange_gdal.so";

struct GeoTiffModule {
  WriteFunction write = nullptr;
  std::string failure;  ///< why write is null: every path tried
};

/// The folder of the executable or shared library this code was linked into.
fs::path folderOfThisBinary() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&writeGeoTiff), &info) != 0 && info.dli_fname && fs::path(info.dli_fname).has_parent_path())
    return fs::path(info.dli_fname).parent_path();
  std::error_code ec;  // the main program: dladdr names it by argv[0], which may hold no folder
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

std::vector<fs::path> moduleFolders() {
  if (const char* dir = std::getenv("VOLCHANGE_MODULE_DIR"); dir && *dir) return {dir};
  std::vector<fs::path> folders;
  if (const fs::path here = folderOfThisBinary(); !here.empty()) folders.push_back(here / ".." / "lib" / "volchange");
  folders.emplace_back(VOLCHANGE_MODULE_BUILD_DIR);
  folders.emplace_back(VOLCHANGE_MODULE_INSTALL_DIR);
  return folders;
}

GeoTiffModule loadModule() {
  std::string tried;
  for (const fs::path& folder : moduleFolders()) {
    const fs::path path = folder / kModuleName;
    std::error_code ec;
    if (!fs::exists(path, ec)) {
      tried += "\n  " + path.string() + ": no such file";
      continue;
    }
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      tried += "\n  " + path.string() + ": " + dlerror();
      continue;
    }
    const auto init = reinterpret_cast<InitFunction>(dlsym(handle, "volchange_geotiff_init"));
    const auto write = reinterpret_cast<WriteFunction>(dlsym(handle, "volchange_geotiff_write"));
    if (!init || !write) {
      tried += "\n  " + path.string() + ": not volchange's GDAL module (volchange_geotiff_init/write missing)";
      continue;
    }
    init();
    return {write, ""};  // never unloaded: GDAL's drivers stay registered for the process
  }
  return {nullptr, std::string("cannot load volchange's GDAL module ") + kModuleName + " (set VOLCHANGE_MODULE_DIR "
                   "to its folder); tried:" + tried};
}

const std::shared_future<GeoTiffModule>& module() {
  static std::once_flag once;
  static std::shared_future<GeoTiffModule> loaded;
  std::call_once(once, [] { loaded = std::async(std::launch::async, loadModule).share(); });
  return loaded;
}

}  // namespace

void loadGeoTiffWriterInBackground() { module(); }

void writeGeoTiff(const std::string& path, const FloatRaster& raster) {
  if (raster.width <= 0 || raster.height <= 0) throw FileError(path, "", "a raster of no cell: nothing to write");
  if (raster.values.size() != static_cast<std::size_t>(raster.width) * raster.height)
    throw FileError(path, "", "the raster holds " + std::to_string(raster.values.size()) + " values for " +
                                  std::to_string(raster.width) + " x " + std::to_string(raster.height) + " cells");
  const GeoTiffModule& gdal = module().get();
  if (!gdal.write) throw Error(gdal.failure);
  AtomicFile file(path);
  char error[1024] = "";
  if (gdal.write(file.tempPath().c_str(), raster.width, raster.height, raster.geotransform.data(), raster.nodata,
                 raster.description.c_str(), raster.values.data(), error, sizeof error) != 0)
    throw FileError(path, "", error);
  file.commit();
}

}  // namespace volchange
