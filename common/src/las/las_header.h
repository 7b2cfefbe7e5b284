#pragma once
// The LAS public header block, as bytes and as values. Private to volchange_common.

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace volchange::las {

struct Header {
  std::uint8_t version_major = 1;
  std::uint8_t version_minor = 2;
  std::uint16_t file_source_id = 0;
  std::uint16_t global_encoding = 0;
  std::array<std::uint8_t, 16> project_guid{};
  std::string system_identifier;
  std::string generating_software;
  std::uint16_t creation_day = 0;
  std::uint16_t creation_year = 0;
  std::uint16_t header_size = 0;
  std::uint32_t offset_to_points = 0;
  std::uint32_t vlr_count = 0;
  std::uint8_t point_format_byte = 0;  // as stored: bits 6 and 7 flag a LAZ file
  std::uint16_t record_length = 0;
  std::uint32_t legacy_point_count = 0;
  std::array<std::uint32_t, 5> legacy_points_by_return{};
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  std::uint64_t waveform_start = 0;  // 1.3+
  std::uint64_t evlr_start = 0;      // 1.4
  std::uint32_t evlr_count = 0;      // 1.4
  std::uint64_t point_count = 0;     // 1.4
  std::array<std::uint64_t, 15> points_by_return{};  // 1.4

  int pointFormat() const { return point_format_byte & 0x3f; }
  bool compressed() const { return (point_format_byte & 0xc0) != 0; }
};

/// Decodes the first \p size bytes of a file (at least kMinHeaderSize). Fields the version defines
/// past \p size are left at zero.
Header decodeHeader(const std::uint8_t* bytes, std::size_t size);

/// The header block of LAS 1.version_minor, headerSize(version_minor) bytes.
void encodeHeader(const Header& header, std::uint8_t* bytes);

}  // namespace volchange::las
