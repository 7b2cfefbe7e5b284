#pragma once
/// \file
/// PCD through PCL's reader and writer (PCL stays inside the .cpp).

#include <volchange/common/cloud_io.h>

namespace volchange {

PointCloud readPcd(const std::string& path, const ReadOptions& options);
/// PCL writes to a path: \p path is the temporary file that writeCloud renames into place.
void writePcd(const std::string& path, const PointCloud& cloud, const WriteOptions& options);

}  // namespace volchange
