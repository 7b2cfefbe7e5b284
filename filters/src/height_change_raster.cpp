// The per-cell height change as GIS layers: a float32 GeoTIFF and a CSV, both in global coordinates.

#include <volchange/filters/volume_from_changed_voxels.h>

#include <volchange/common/atomic_file.h>
#include <volchange/common/error.h>
#include <volchange/common/geotiff.h>

#include <cstdio>
#include <ostream>

namespace volchange {

void writeHeightChangeGeoTiff(const std::string& path, const VolumeFromChangedVoxels::Summary& s,
                              const Eigen::Vector3d& shift) {
  if (s.cells.empty() || s.nx <= 0 || s.ny <= 0)
    throw FileError(path, "", "no changed cells: nothing to write as a raster");
  FloatRaster raster;
  raster.width = s.nx;
  raster.height = s.ny;
  // Row 0 is the northern edge: y runs downwards in the raster.
  raster.geotransform = {s.origin.x() + shift.x(), s.grid_size, 0.0, s.origin.y() + shift.y() + s.ny * s.grid_size,
                         0.0, -s.grid_size};
  raster.nodata = kHeightChangeNodata;
  raster.description = "height change (target - reference), m";
  raster.values.assign(static_cast<std::size_t>(s.nx) * s.ny, kHeightChangeNodata);
  for (const auto& c : s.cells)
    raster.values[static_cast<std::size_t>(s.ny - 1 - c.iy) * s.nx + c.ix] = static_cast<float>(c.height_change);
  writeGeoTiff(path, raster);
}

void writeHeightChangeCsv(const std::string& path, const VolumeFromChangedVoxels::Summary& s,
                          const Eigen::Vector3d& shift) {
  writeFileAtomically(path, [&](std::ostream& out) {
    out << "x,y,reference_height,target_height,height_change,height_change_sigma\n";
    char line[256];
    for (const auto& c : s.cells) {
      const double x = s.origin.x() + (c.ix + 0.5) * s.grid_size + shift.x();
      const double y = s.origin.y() + (c.iy + 0.5) * s.grid_size + shift.y();
      std::snprintf(line, sizeof line, "%.3f,%.3f,%.4f,%.4f,%.4f,%.4f\n", x, y, c.reference_height + shift.z(),
                    c.target_height + shift.z(), c.height_change, c.height_change_sigma);
      out << line;
    }
  });
}

}  // namespace volchange
