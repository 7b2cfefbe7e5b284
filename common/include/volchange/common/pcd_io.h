#pragma once
/// \file
/// PCD (ascii, binary and binary_compressed in; binary out, as PCL writes it), without PCL: reading a PCD
/// must not load PCL and VTK into every program that reads clouds.

#include <volchange/common/cloud_io.h>

namespace volchange {

PointCloud readPcd(const std::string& path, const ReadOptions& options);
/// \p path is the temporary file that writeCloud renames into place.
void writePcd(const std::string& path, const PointCloud& cloud, const WriteOptions& options);

}  // namespace volchange
