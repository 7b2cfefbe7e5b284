// The per-cell height change as GIS layers: a float32 GeoTIFF and a CSV, both in global coordinates.

#include <volchange/filters/volume_from_changed_voxels.h>

#include <volchange/common/atomic_file.h>
#include <volchange/common/error.h>

#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ostream>
#include <string>
#include <vector>

namespace volchange {

namespace {

/// A little-endian classic TIFF under construction. GDAL would do it, but loading GDAL (over a hundred
/// shared libraries) cost `volchange detect` more start-up time than writing this one band does.
class TiffBuffer {
 public:
  std::string bytes;
  void u16(std::uint16_t v) { put(v, 2); }
  void u32(std::uint32_t v) { put(v, 4); }
  void f64(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, 8);
    put(bits, 8);
  }
  void pad() {
    if (bytes.size() % 2) bytes.push_back('\0');  // TIFF offsets are word aligned
  }

 private:
  void put(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) bytes.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  }
};

enum TiffType : std::uint16_t { kAscii = 2, kShort = 3, kLong = 4, kDouble = 12 };

/// One IFD entry with its values already encoded (little-endian).
struct TiffEntry {
  std::uint16_t tag;
  TiffType type;
  std::uint32_t count;
  std::string values;
};

TiffEntry shorts(std::uint16_t tag, const std::vector<std::uint16_t>& v) {
  TiffBuffer b;
  for (auto x : v) b.u16(x);
  return {tag, kShort, static_cast<std::uint32_t>(v.size()), b.bytes};
}
TiffEntry longs(std::uint16_t tag, const std::vector<std::uint32_t>& v) {
  TiffBuffer b;
  for (auto x : v) b.u32(x);
  return {tag, kLong, static_cast<std::uint32_t>(v.size()), b.bytes};
}
TiffEntry doubles(std::uint16_t tag, const std::vector<double>& v) {
  TiffBuffer b;
  for (auto x : v) b.f64(x);
  return {tag, kDouble, static_cast<std::uint32_t>(v.size()), b.bytes};
}
TiffEntry ascii(std::uint16_t tag, const std::string& text) {
  return {tag, kAscii, static_cast<std::uint32_t>(text.size() + 1), text + '\0'};
}

}  // namespace

void writeHeightChangeGeoTiff(const std::string& path, const VolumeFromChangedVoxels::Summary& s,
                              const Eigen::Vector3d& shift) {
  if (s.cells.empty() || s.nx <= 0 || s.ny <= 0)
    throw FileError(path, "", "no changed cells: nothing to write as a raster");
  // Row 0 is the northern edge: y runs downwards in the raster.
  std::vector<float> values(static_cast<std::size_t>(s.nx) * s.ny, kHeightChangeNodata);
  for (const auto& c : s.cells)
    values[static_cast<std::size_t>(s.ny - 1 - c.iy) * s.nx + c.ix] = static_cast<float>(c.height_change);

  // Deflate-compressed strips of about 64 KiB of samples: the raster is mostly nodata.
  const std::uint32_t rows_per_strip = std::max<std::uint32_t>(1, 16384 / static_cast<std::uint32_t>(s.nx));
  TiffBuffer tiff;
  tiff.bytes = std::string("II*\0", 4);
  tiff.u32(0);  // the IFD's offset, patched below
  std::vector<std::uint32_t> offsets, counts;
  for (std::uint32_t row = 0; row < static_cast<std::uint32_t>(s.ny); row += rows_per_strip) {
    const std::uint32_t rows = std::min<std::uint32_t>(rows_per_strip, s.ny - row);
    TiffBuffer raw;
    for (std::size_t i = static_cast<std::size_t>(row) * s.nx; i < static_cast<std::size_t>(row + rows) * s.nx; ++i) {
      std::uint32_t bits;
      std::memcpy(&bits, &values[i], 4);
      raw.u32(bits);
    }
    uLongf packed_size = compressBound(raw.bytes.size());
    std::string packed(packed_size, '\0');
    if (compress2(reinterpret_cast<Bytef*>(packed.data()), &packed_size,
                  reinterpret_cast<const Bytef*>(raw.bytes.data()), raw.bytes.size(), Z_DEFAULT_COMPRESSION) != Z_OK)
      throw FileError(path, "", "cannot compress the raster");
    offsets.push_back(static_cast<std::uint32_t>(tiff.bytes.size()));
    counts.push_back(static_cast<std::uint32_t>(packed_size));
    tiff.bytes.append(packed.data(), packed_size);
    tiff.pad();
  }
  char nodata[32];
  std::snprintf(nodata, sizeof nodata, "%.9g", kHeightChangeNodata);
  // GeoTIFF: pixel (0, 0)'s corner at the north-west corner, global coordinates. No CRS is known, so
  // no GeoKeyDirectory, as GDAL writes it (pixel-is-area is the default).
  // The band's description and nodata as GDAL writes them (its private tags 42112 and 42113).
  const std::vector<TiffEntry> entries = {
      longs(256, {static_cast<std::uint32_t>(s.nx)}),  // ImageWidth
      longs(257, {static_cast<std::uint32_t>(s.ny)}),  // ImageLength
      shorts(258, {32}),                               // BitsPerSample
      shorts(259, {8}),                                // Compression: Deflate
      shorts(262, {1}),                                // Photometric: BlackIsZero
      longs(273, offsets),                             // StripOffsets
      shorts(277, {1}),                                // SamplesPerPixel
      longs(278, {rows_per_strip}),                    // RowsPerStrip
      longs(279, counts),                              // StripByteCounts
      shorts(284, {1}),                                // PlanarConfiguration: contiguous
      shorts(339, {3}),                                // SampleFormat: IEEE float
      doubles(33550, {s.grid_size, s.grid_size, 0.0}),  // ModelPixelScale
      doubles(33922, {0.0, 0.0, 0.0, s.origin.x() + shift.x(), s.origin.y() + shift.y() + s.ny * s.grid_size, 0.0}),
      ascii(42112, "<GDALMetadata>\n  <Item name=\"DESCRIPTION\" sample=\"0\" role=\"description\">"
                   "height change (target - reference), m</Item>\n</GDALMetadata>"),
      ascii(42113, nodata),
  };
  const std::uint32_t ifd = static_cast<std::uint32_t>(tiff.bytes.size());
  for (int i = 0; i < 4; ++i) tiff.bytes[4 + i] = static_cast<char>((ifd >> (8 * i)) & 0xff);
  std::uint32_t data = ifd + 2 + 12 * static_cast<std::uint32_t>(entries.size()) + 4;  // values after the IFD
  std::string overflow;
  tiff.u16(static_cast<std::uint16_t>(entries.size()));
  for (const auto& e : entries) {
    tiff.u16(e.tag);
    tiff.u16(e.type);
    tiff.u32(e.count);
    if (e.values.size() <= 4) {
      tiff.bytes += e.values + std::string(4 - e.values.size(), '\0');
    } else {
      tiff.u32(data + static_cast<std::uint32_t>(overflow.size()));
      overflow += e.values;
      if (overflow.size() % 2) overflow.push_back('\0');
    }
  }
  tiff.u32(0);  // no next IFD
  tiff.bytes += overflow;
  writeFileAtomically(path, [&](std::ostream& out) { out.write(tiff.bytes.data(), static_cast<std::streamsize>(tiff.bytes.size())); });
}

void writeHeightChangeCsv(const std::string& path, const VolumeFromChangedVoxels::Summary& s,
                          const Eigen::Vector3d& shift) {
  writeFileAtomically(path, [&](std::ostream& out) {
    out << "x,y,reference_height,target_height,height_change\n";
    char line[256];
    for (const auto& c : s.cells) {
      const double x = s.origin.x() + (c.ix + 0.5) * s.grid_size + shift.x();
      const double y = s.origin.y() + (c.iy + 0.5) * s.grid_size + shift.y();
      std::snprintf(line, sizeof line, "%.3f,%.3f,%.4f,%.4f,%.4f\n", x, y, c.reference_height + shift.z(),
                    c.target_height + shift.z(), c.height_change);
      out << line;
    }
  });
}

}  // namespace volchange
