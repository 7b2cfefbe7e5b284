#pragma once
/// \file
/// PLY (ascii, binary little/big endian; float or double coordinates; every other vertex property
/// kept as a named scalar field; other elements such as faces skipped).

#include <volchange/common/cloud_io.h>

#include <iosfwd>

namespace volchange {

PointCloud readPly(const std::string& path, const ReadOptions& options);
void writePly(std::ostream& out, const PointCloud& cloud, const WriteOptions& options);

}  // namespace volchange
