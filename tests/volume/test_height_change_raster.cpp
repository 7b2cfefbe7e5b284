// The height-change layers read back: GeoTIFF with GDAL (georeferencing, values, nodata) and the CSV.

#include "test_support.h"

#include <volchange/common/error.h>
#include <volchange/filters/volume_from_changed_voxels.h>

#include <gdal_priv.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

namespace volchange {
namespace {

using Volume = VolumeFromChangedVoxels;

/// Three cells of a 4 x 3 grid, at a UTM-sized shift.
Volume::Summary threeCells() {
  Volume::Summary s;
  s.grid_size = 0.5;
  s.origin = Eigen::Vector2d(10.0, 20.0);
  s.nx = 4;
  s.ny = 3;
  s.cells = {{0, 0, 5.0, 1.0, -4.0}, {3, 0, 2.0, 2.25, 0.25}, {1, 2, 7.0, 3.5, -3.5}};
  s.cells[0].height_change_sigma = 0.0625;
  return s;
}

const Eigen::Vector3d kShift(512000.0, 5403000.0, 120.0);

TEST(HeightChangeRaster, GeoTiffReadsBackGeoreferencedWithNodata) {
  test::TempDir dir;
  const std::string path = dir.file("dh.tif");
  writeHeightChangeGeoTiff(path, threeCells(), kShift);
  GDALAllRegister();
  GDALDataset* ds = static_cast<GDALDataset*>(GDALOpen(path.c_str(), GA_ReadOnly));
  ASSERT_NE(ds, nullptr);
  EXPECT_EQ(ds->GetRasterXSize(), 4);
  EXPECT_EQ(ds->GetRasterYSize(), 3);
  double gt[6];
  ASSERT_EQ(ds->GetGeoTransform(gt), CE_None);
  EXPECT_DOUBLE_EQ(gt[0], 512010.0);       // west edge, global
  EXPECT_DOUBLE_EQ(gt[3], 5403021.5);      // north edge = origin.y + ny * s, global
  EXPECT_DOUBLE_EQ(gt[1], 0.5);
  EXPECT_DOUBLE_EQ(gt[5], -0.5);
  EXPECT_DOUBLE_EQ(gt[2], 0.0);
  EXPECT_DOUBLE_EQ(gt[4], 0.0);
  GDALRasterBand* band = ds->GetRasterBand(1);
  EXPECT_EQ(band->GetRasterDataType(), GDT_Float32);
  int has_nodata = 0;
  EXPECT_EQ(band->GetNoDataValue(&has_nodata), kHeightChangeNodata);
  EXPECT_TRUE(has_nodata);
  std::vector<float> v(12);
  ASSERT_EQ(band->RasterIO(GF_Read, 0, 0, 4, 3, v.data(), 4, 3, GDT_Float32, 0, 0), CE_None);
  GDALClose(ds);
  // Raster rows run north to south: cell iy = 0 is the last row.
  EXPECT_FLOAT_EQ(v[2 * 4 + 0], -4.0f);
  EXPECT_FLOAT_EQ(v[2 * 4 + 3], 0.25f);
  EXPECT_FLOAT_EQ(v[0 * 4 + 1], -3.5f);
  int nodata = 0;
  for (float x : v) nodata += x == kHeightChangeNodata;
  EXPECT_EQ(nodata, 9);
}

TEST(HeightChangeRaster, GeoTiffOfNothingIsAnError) {
  test::TempDir dir;
  EXPECT_THROW(writeHeightChangeGeoTiff(dir.file("x.tif"), Volume::Summary{}, kShift), FileError);
  EXPECT_THROW(writeHeightChangeGeoTiff(dir.path() + "/missing/x.tif", threeCells(), kShift), FileError);
}

TEST(HeightChangeRaster, CsvHoldsGlobalCellCentresAndHeights) {
  test::TempDir dir;
  const std::string path = dir.file("dh.csv");
  writeHeightChangeCsv(path, threeCells(), kShift);
  std::istringstream in(test::readText(path));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "x,y,reference_height,target_height,height_change,height_change_sigma");
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::istringstream fields(line);
    for (std::string f; std::getline(fields, f, ',');) row.push_back(std::stod(f));
    ASSERT_EQ(row.size(), 6u) << line;
    rows.push_back(row);
  }
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_NEAR(rows[0][0], 512010.25, 1e-6);
  EXPECT_NEAR(rows[0][1], 5403020.25, 1e-6);
  EXPECT_NEAR(rows[0][2], 125.0, 1e-6);
  EXPECT_NEAR(rows[0][3], 121.0, 1e-6);
  EXPECT_NEAR(rows[0][4], -4.0, 1e-6);
  EXPECT_NEAR(rows[0][5], 0.0625, 1e-6);
  EXPECT_NEAR(rows[2][0], 512010.75, 1e-6);
  EXPECT_NEAR(rows[2][1], 5403021.25, 1e-6);
  EXPECT_NEAR(rows[2][4], -3.5, 1e-6);
}

}  // namespace
}  // namespace volchange
