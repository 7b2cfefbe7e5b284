#pragma once
/// \file
/// A float raster written as GeoTIFF by GDAL. GDAL comes in a module (libvolchange_gdal.so) loaded when the
/// first raster is written, not at start-up: its ~110 shared libraries, bound at load time, cost a program
/// ~70 ms before main (more than reading a 500,000-point cloud), and most runs of most tools write no raster.
///
/// \code
///   volchange::loadGeoTiffWriterInBackground();  // at the start of a run that ends with a raster
///   ...
///   volchange::FloatRaster r;
///   r.width = nx; r.height = ny; r.geotransform = {x0, s, 0, y0 + ny * s, 0, -s}; r.nodata = -9999;
///   r.values.assign(nx * ny, -9999);
///   volchange::writeGeoTiff("dh.tif", r);
/// \endcode
/// The module is looked for in $VOLCHANGE_MODULE_DIR when that is set (only there), else in
/// ../lib/volchange beside the binary that holds this code, the build tree's lib/volchange, and the install
/// prefix's lib/volchange.

#include <array>
#include <string>
#include <vector>

namespace volchange {

/// One float32 band, row 0 the northern edge.
struct FloatRaster {
  int width = 0;
  int height = 0;
  /// GDAL's affine georeferencing in global coordinates: x = g[0] + col g[1] + row g[2], y = g[3] + col g[4] + row g[5].
  std::array<double, 6> geotransform{0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
  float nodata = -9999.0f;
  std::string description;    ///< the band's
  std::vector<float> values;  ///< width * height, row by row
};

/// Writes \p raster to \p path (DEFLATE, tiled) through a temporary file renamed into place. Throws FileError
/// for a raster of no cell or a values size other than width * height, and with GDAL's message when GDAL
/// cannot write; volchange::Error when the GDAL module cannot be loaded (each path tried, and why).
void writeGeoTiff(const std::string& path, const FloatRaster& raster);

/// Starts loading the GDAL module on a thread of its own, so that a later writeGeoTiff does not wait for it;
/// meant for the start of a run that will write a raster. A second call does nothing; a loading failure is
/// reported by writeGeoTiff.
void loadGeoTiffWriterInBackground();

}  // namespace volchange
