#pragma once
/// \file
/// LAS 1.0-1.4, point formats 0-10, read and write (ASPRS LAS specifications 1.0 to 1.4 R15), and LAZ
/// (LASzip-compressed LAS): read for point formats 0-3 (compressor 2, chunked) and 6-8 (compressor 3,
/// layered; COPC files included, their copc VLR and hierarchy EVLR kept), written for the same formats.
/// LASzip's old compressor 1 and the waveform formats in LAZ are refused with a message naming them.
///
/// \code
///   volchange::PointCloud c = volchange::readLas("survey.las", {});
///   const volchange::ScalarField* cls = c.field("classification");
///   // ... filter c ...
///   volchange::writeCloud("filtered.las", c);   // same version, format, scale, offset and VLRs
/// \endcode
///
/// Reading. Every attribute of the point record becomes a named scalar field: intensity,
/// return_number, number_of_returns, classification, scan_direction_flag, edge_of_flight_line,
/// synthetic, key_point, withheld, overlap (formats 6-10), scanner_channel (6-10), scan_angle,
/// user_data, point_source_id, gps_time, red, green, blue, nir, and for the waveform formats
/// (4, 5, 9, 10) wave_packet_descriptor_index, waveform_data_offset, waveform_packet_size,
/// return_point_waveform_location, waveform_xt, waveform_yt, waveform_zt. scan_angle keeps the file's
/// unit, which its type tells: int8 is the legacy rank in whole degrees, int16 the LAS 1.4 angle in
/// 0.006 degree steps. Classification keeps only its class bits in formats 0-5 (the flags are fields
/// of their own). The attributes every format has (intensity to point_source_id) are left out when
/// every point holds the default a writer puts there (0, or 1 for return_number and
/// number_of_returns): all-zero flags cost no memory, and LAS -> LAS writes the same bytes back. A
/// format's own attributes (gps_time, RGB, NIR, waveform) and extra bytes are always kept.
/// Each field of the extra-bytes VLR becomes a field of its own name (an array field "Colors" of three
/// values becomes Colors_0, Colors_1, Colors_2); a field with a scale or an offset is read as float64
/// with both applied. The shift is chosen by ReadOptions.shift from the first point,
/// as every volchange reader does, so that the clouds of one project read alike whatever their format.
/// A point block shorter than the header's point count is read as far as whole records go, with a
/// warning; a file that holds none of the points it announces is refused.
///
/// Writing. A cloud read from LAS (source.las set) is written with its version, point format, scale,
/// offset and VLRs; the offset changes only when the coordinates no longer fit int32 at that scale
/// (it becomes the data's centre rounded to a power of ten a million scale steps wide).
/// The format is promoted to the smallest one of the same family that also holds gps_time, RGB or
/// NIR when the cloud has gained them (1 + RGB -> 3, 6 + NIR -> 8, ...), and the version raised to the
/// least one that has that format. Any other cloud gets scale WriteOptions::las_scale, offset = its
/// shift (zero when unshifted), and
///  - LAS 1.4 point format 6/7/8 (8 with nir, 7 with red/green/blue, else 6) when it needs what only
///    1.4 records hold: a nir, overlap or scanner_channel field, a class above 31, a return number
///    above 7, or more than 2^32-1 points;
///  - else point format 0-3 (gps_time -> 1, RGB -> 2, both -> 3), in LAS 1.4 when extra bytes are
///    needed (the extra-bytes VLR is a 1.4 feature) and in LAS 1.2 otherwise.
/// Fields with no slot in the chosen format are written as extra bytes with their name and type.
/// A missing return_number / number_of_returns is written as 1 (a single return: what a
/// photogrammetric point is). RGB from 8-bit fields is scaled to 16 bits (x257). Values that do not fit
/// their slot, and coordinates that do not fit int32, are an Error: nothing is ever wrapped or clamped.
/// To choose a format, set source.las to a LasLayout with that format (and version).

#include <volchange/common/cloud_io.h>

#include <array>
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
  /// An extended VLR (LAS 1.3 waveform record, LAS 1.4 EVLR), stored after the points.
  bool extended = false;
};

/// One value described by the extra-bytes VLR (LASF_Spec, record 4). Arrays of the deprecated types
/// 11-30 are split into one entry per element, named NAME_0, NAME_1, NAME_2.
struct LasExtraBytes {
  std::string name;
  /// 1 uint8, 2 int8, 3 uint16, 4 int16, 5 uint32, 6 int32, 7 uint64, 8 int64, 9 float32, 10 float64.
  std::uint8_t data_type = 10;
  bool has_no_data = false;
  bool has_scale = false;
  bool has_offset = false;
  double no_data = 0.0;
  double scale = 1.0;
  double offset = 0.0;
  std::string description;
};

/// What a LAS file said about its own layout; a LAS writer given a cloud read from LAS reuses it.
struct LasLayout {
  std::uint8_t version_major = 1;
  std::uint8_t version_minor = 2;
  std::uint8_t point_format = 0;
  Eigen::Vector3d scale = Eigen::Vector3d::Constant(0.001);
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  /// VLRs then EVLRs, in file order, as read (including the extra-bytes VLR, which a writer regenerates).
  std::vector<LasVlr> vlrs;
  /// The extra-bytes fields as described; a writer stores a field of the same name and type alike.
  std::vector<LasExtraBytes> extra_bytes;
  std::uint16_t file_source_id = 0;
  /// Bit 0: GPS time is adjusted standard time (else GPS week time); bit 4: the CRS is WKT.
  std::uint16_t global_encoding = 0;
  std::array<std::uint8_t, 16> project_guid{};
  std::string system_identifier;
};

/// Reads a LAS file. Throws FileError(path, where, what) on a file it cannot read; what it could read
/// past a defect is recorded in source.warnings.
PointCloud readLas(const std::string& path, const ReadOptions& options);
/// Writes \p cloud as LAS, global coordinates restored. Throws Error when a coordinate or a value does
/// not fit the file (nothing is clamped); the caller (writeCloud) then removes the partial output.
void writeLas(std::ostream& out, const PointCloud& cloud, const WriteOptions& options);
/// Writes \p cloud as LAZ: the layout writeLas would choose, the records compressed as LASzip does
/// (compressor 2 for point formats 0-3, 3 for 6-8, 50,000 points per chunk, with the chunk table and the
/// laszip VLR). Formats with waveform packets (4, 5, 9, 10) are an Error.
void writeLaz(std::ostream& out, const PointCloud& cloud, const WriteOptions& options);

}  // namespace volchange
