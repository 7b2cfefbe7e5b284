// The per-cell height change as GIS layers: a float32 GeoTIFF and a CSV, both in global coordinates.

#include <volchange/filters/volume_from_changed_voxels.h>

#include <volchange/common/atomic_file.h>
#include <volchange/common/error.h>

#include <cpl_conv.h>
#include <cpl_error.h>
#include <gdal_priv.h>

#include <cstdio>
#include <memory>
#include <ostream>
#include <vector>

namespace volchange {

namespace {
struct DatasetCloser {
  void operator()(GDALDataset* d) const { GDALClose(d); }
};
}  // namespace

void writeHeightChangeGeoTiff(const std::string& path, const VolumeFromChangedVoxels::Summary& s,
                              const Eigen::Vector3d& shift) {
  if (s.cells.empty() || s.nx <= 0 || s.ny <= 0)
    throw FileError(path, "", "no changed cells: nothing to write as a raster");
  GDALAllRegister();
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("GTiff");
  if (!driver) throw FileError(path, "", "GDAL has no GTiff driver");
  AtomicFile file(path);
  {
    char** create_options = nullptr;
    create_options = CSLSetNameValue(create_options, "COMPRESS", "DEFLATE");
    create_options = CSLSetNameValue(create_options, "TILED", "YES");
    CPLPushErrorHandler(CPLQuietErrorHandler);  // GDAL's message goes into the exception, not on stderr
    std::unique_ptr<GDALDataset, DatasetCloser> ds(
        driver->Create(file.tempPath().c_str(), s.nx, s.ny, 1, GDT_Float32, create_options));
    CPLPopErrorHandler();
    CSLDestroy(create_options);
    if (!ds) throw FileError(path, "", std::string("GDAL cannot create the file: ") + CPLGetLastErrorMsg());
    // Row 0 is the northern edge: y runs downwards in the raster.
    double transform[6] = {s.origin.x() + shift.x(), s.grid_size, 0.0,
                           s.origin.y() + shift.y() + s.ny * s.grid_size, 0.0, -s.grid_size};
    ds->SetGeoTransform(transform);
    std::vector<float> values(static_cast<std::size_t>(s.nx) * s.ny, kHeightChangeNodata);
    for (const auto& c : s.cells)
      values[static_cast<std::size_t>(s.ny - 1 - c.iy) * s.nx + c.ix] = static_cast<float>(c.height_change);
    GDALRasterBand* band = ds->GetRasterBand(1);
    band->SetNoDataValue(kHeightChangeNodata);
    band->SetDescription("height change (target - reference), m");
    if (band->RasterIO(GF_Write, 0, 0, s.nx, s.ny, values.data(), s.nx, s.ny, GDT_Float32, 0, 0) != CE_None)
      throw FileError(path, "", std::string("GDAL write failed: ") + CPLGetLastErrorMsg());
    ds->FlushCache();
  }  // closed before the rename: GDAL writes the directory on close
  file.commit();
}

void writeHeightChangeCsv(const std::string& path, const VolumeFromChangedVoxels::Summary& s,
                          const Eigen::Vector3d& shift) {
  writeFileAtomically(path, [&](std::ostream& out) {
    out << "x,y,reference_height,target_height,height_change\n";
    char line[256];
    for (const auto& c : s.cells) {
      const double x = s.origin.x() + (c.ix + 0.5) * s.grid_size + shift.x();
      const double y = s.origin.y() + (c.iy + 0.5) * s.grid_size + shift.y();
      std::snprintf(line, sizeof line, "%.3f,%.3f,%.4f,%.4f,%.4f\n", x, y, c.reference_height + shift.z(),
                    c.target_height + shift.z(), c.height_change);
      out << line;
    }
  });
}

}  // namespace volchange
