// The GDAL side of volchange/common/geotiff.h, built as the module libvolchange_gdal.so: a C interface, so that
// the loader needs nothing from GDAL's headers, and GDAL's libraries load only with it.

#include <cpl_conv.h>
#include <cpl_error.h>
#include <gdal_priv.h>

#include <cstddef>
#include <cstdio>

namespace {

void setError(char* error, std::size_t size, const char* what) {
  std::snprintf(error, size, "%s%s%s", what, CPLGetLastErrorMsg()[0] ? ": " : "", CPLGetLastErrorMsg());
}

}  // namespace

extern "C" {

/// Registers GDAL's drivers (once: GDALAllRegister returns at once when they are).
__attribute__((visibility("default"))) void volchange_geotiff_init() { GDALAllRegister(); }

/// Writes one float32 band at \p path; returns 0, or 1 with the reason in \p error.
__attribute__((visibility("default"))) int volchange_geotiff_write(const char* path, int width, int height,
                                                                    const double* geotransform, float nodata,
                                                                    const char* description, const float* values,
                                                                    char* error, std::size_t error_size) {
  GDALAllRegister();
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("GTiff");
  if (!driver) {
    setError(error, error_size, "GDAL has no GTiff driver");
    return 1;
  }
  char** create_options = nullptr;
  create_options = CSLSetNameValue(create_options, "COMPRESS", "DEFLATE");
  create_options = CSLSetNameValue(create_options, "TILED", "YES");
  CPLErrorReset();
  CPLPushErrorHandler(CPLQuietErrorHandler);  // GDAL's message goes to the caller's exception, not on stderr
  GDALDataset* ds = driver->Create(path, width, height, 1, GDT_Float32, create_options);
  CSLDestroy(create_options);
  bool ok = ds != nullptr;
  if (!ok) setError(error, error_size, "GDAL cannot create the file");
  if (ok) {
    double transform[6];
    for (int i = 0; i < 6; ++i) transform[i] = geotransform[i];
    ds->SetGeoTransform(transform);
    GDALRasterBand* band = ds->GetRasterBand(1);
    band->SetNoDataValue(nodata);
    band->SetDescription(description);
    ok = band->RasterIO(GF_Write, 0, 0, width, height, const_cast<float*>(values), width, height, GDT_Float32, 0,
                        0) == CE_None;
    if (!ok) setError(error, error_size, "GDAL write failed");
  }
  if (ds) {
    ds->FlushCache();
    GDALClose(ds);  // writes the directory: only a closed file is complete
    if (ok && CPLGetLastErrorType() >= CE_Failure) {
      setError(error, error_size, "GDAL failed closing the file");
      ok = false;
    }
  }
  CPLPopErrorHandler();
  return ok ? 0 : 1;
}

}  // extern "C"
