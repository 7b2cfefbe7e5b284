#include "las_header.h"

#include "las_format.h"

#include <algorithm>

namespace volchange::las {

namespace {

Eigen::Vector3d load3(const std::uint8_t* p) {
  return {loadLE<double>(p), loadLE<double>(p + 8), loadLE<double>(p + 16)};
}

void store3(std::uint8_t* p, const Eigen::Vector3d& v) {
  for (int k = 0; k < 3; ++k) storeLE<double>(p + 8 * k, v[k]);
}

}  // namespace

Header decodeHeader(const std::uint8_t* b, std::size_t size) {
  Header h;
  h.version_major = b[24];
  h.version_minor = b[25];
  // Reserved before LAS 1.1 (file source ID) and 1.2 (global encoding): whatever is there means nothing.
  if (h.version_minor >= 1) h.file_source_id = loadLE<std::uint16_t>(b + 4);
  if (h.version_minor >= 2) h.global_encoding = loadLE<std::uint16_t>(b + 6);
  std::copy_n(b + 8, 16, h.project_guid.begin());
  h.system_identifier = loadText(b + 26, 32);
  h.generating_software = loadText(b + 58, 32);
  h.creation_day = loadLE<std::uint16_t>(b + 90);
  h.creation_year = loadLE<std::uint16_t>(b + 92);
  h.header_size = loadLE<std::uint16_t>(b + 94);
  h.offset_to_points = loadLE<std::uint32_t>(b + 96);
  h.vlr_count = loadLE<std::uint32_t>(b + 100);
  h.point_format_byte = b[104];
  h.record_length = loadLE<std::uint16_t>(b + 105);
  h.legacy_point_count = loadLE<std::uint32_t>(b + 107);
  for (int r = 0; r < 5; ++r) h.legacy_points_by_return[r] = loadLE<std::uint32_t>(b + 111 + 4 * r);
  h.scale = load3(b + 131);
  h.offset = load3(b + 155);
  for (int k = 0; k < 3; ++k) {
    h.max[k] = loadLE<double>(b + 179 + 16 * k);
    h.min[k] = loadLE<double>(b + 187 + 16 * k);
  }
  const std::size_t known = std::min<std::size_t>(size, h.header_size);
  if (h.version_minor >= 3 && known >= 235) h.waveform_start = loadLE<std::uint64_t>(b + 227);
  if (h.version_minor >= 4 && known >= 375) {
    h.evlr_start = loadLE<std::uint64_t>(b + 235);
    h.evlr_count = loadLE<std::uint32_t>(b + 243);
    h.point_count = loadLE<std::uint64_t>(b + 247);
    for (int r = 0; r < 15; ++r) h.points_by_return[r] = loadLE<std::uint64_t>(b + 255 + 8 * r);
  }
  return h;
}

void encodeHeader(const Header& h, std::uint8_t* b) {
  const std::size_t size = headerSize(h.version_minor);
  std::fill(b, b + size, std::uint8_t{0});
  std::copy_n("LASF", 4, b);
  // LAS 1.0 has no file source ID nor global encoding: those four bytes are reserved there.
  if (h.version_minor >= 1) storeLE(b + 4, h.file_source_id);
  if (h.version_minor >= 2) storeLE(b + 6, h.global_encoding);
  std::copy_n(h.project_guid.begin(), 16, b + 8);
  b[24] = h.version_major;
  b[25] = h.version_minor;
  storeText(b + 26, 32, h.system_identifier);
  storeText(b + 58, 32, h.generating_software);
  storeLE(b + 90, h.creation_day);
  storeLE(b + 92, h.creation_year);
  storeLE(b + 94, static_cast<std::uint16_t>(size));
  storeLE(b + 96, h.offset_to_points);
  storeLE(b + 100, h.vlr_count);
  b[104] = h.point_format_byte;
  storeLE(b + 105, h.record_length);
  storeLE(b + 107, h.legacy_point_count);
  for (int r = 0; r < 5; ++r) storeLE(b + 111 + 4 * r, h.legacy_points_by_return[r]);
  store3(b + 131, h.scale);
  store3(b + 155, h.offset);
  for (int k = 0; k < 3; ++k) {
    storeLE(b + 179 + 16 * k, h.max[k]);
    storeLE(b + 187 + 16 * k, h.min[k]);
  }
  if (h.version_minor >= 3) storeLE(b + 227, h.waveform_start);
  if (h.version_minor >= 4) {
    storeLE(b + 235, h.evlr_start);
    storeLE(b + 243, h.evlr_count);
    storeLE(b + 247, h.point_count);
    for (int r = 0; r < 15; ++r) storeLE(b + 255 + 8 * r, h.points_by_return[r]);
  }
}

}  // namespace volchange::las
