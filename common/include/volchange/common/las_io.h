#pragma once
/// \file
/// LAS 1.0-1.4, point formats 0-10, read and write. LAZ is refused with a clear message.

#include <volchange/common/cloud_io.h>

#include <cstdint>
#include <iosfwd>
#include <vector>

namespace volchange {

/// A variable-length record as stored, kept so that a LAS -> LAS conversion keeps the CRS and the rest.
struct LasVlr {
  std::string user_id;
  std::uint16_t record_id = 0;
  std::string description;
  std::vector<std::uint8_t> data;
};

/// What a LAS file said about its own layout; a LAS writer given a cloud read from LAS reuses it.
struct LasLayout {
  std::uint8_t version_major = 1;
  std::uint8_t version_minor = 2;
  std::uint8_t point_format = 0;
  Eigen::Vector3d scale = Eigen::Vector3d::Constant(0.001);
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::vector<LasVlr> vlrs;
};

PointCloud readLas(const std::string& path, const ReadOptions& options);
void writeLas(std::ostream& out, const PointCloud& cloud, const WriteOptions& options);

}  // namespace volchange
