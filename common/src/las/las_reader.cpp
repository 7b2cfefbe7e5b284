// readLas: header and VLRs checked against the file's size before anything is allocated from them,
// then the point block decoded from memory in large chunks.

#include <volchange/common/error.h>
#include <volchange/common/las_io.h>

#include "../cloud_builder.h"
#include "las_extra_bytes.h"
#include "las_format.h"
#include "las_file.h"
#include "las_header.h"
#include "las_vlr.h"
#include "laz_reader.h"
#include "laz_vlr.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <sys/mman.h>

namespace volchange {

namespace {

using las::Header;
using las::Slot;

constexpr std::size_t kChunkBytes = 4u << 20;  // large enough to amortise the reads, small enough to stay in cache-ish

using las::LasFile;

/// Asks the kernel to back a large buffer that is not yet touched with huge pages: where a page fault
/// is dear (virtual machines), faulting in 4 KiB pages costs more than decoding the points that fill them.
void adviseHugePages(const void* data, std::size_t bytes) {
#ifdef MADV_HUGEPAGE
  const std::uintptr_t page = 4096;
  const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(data) + page - 1) & ~(page - 1);
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(page - 1);
  if (end > begin + (std::uintptr_t{2} << 20)) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#endif
}

template <typename T>
void reserveLarge(std::vector<T>& v, std::size_t n) {
  v.reserve(n);
  adviseHugePages(v.data(), n * sizeof(T));
}

Header readHeader(LasFile& file, std::vector<std::string>& warnings) {
  if (file.size() < las::kMinHeaderSize)
    file.fail("header", "the file is " + std::to_string(file.size()) + " bytes, shorter than a LAS header (227)");
  std::uint8_t bytes[375] = {};
  const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(file.size(), sizeof bytes));
  file.read(0, bytes, n, "header");
  if (std::memcmp(bytes, "LASF", 4) != 0) file.fail("header", "not a LAS file (the signature is not LASF)");
  Header h = las::decodeHeader(bytes, n);

  const std::string version = las::versionText(h.version_major, h.version_minor);
  if (h.version_major != 1 || h.version_minor > 4)
    file.fail("header", "LAS version " + version + " is not supported (1.0 to 1.4)");
  if (h.pointFormat() > las::kMaxPointFormat)
    file.fail("header", "point format " + std::to_string(h.pointFormat()) + " is not defined (LAS has 0 to 10)");
  if (h.header_size < las::kMinHeaderSize)
    file.fail("header", "header size " + std::to_string(h.header_size) + " is smaller than any LAS header (227)");
  if (h.header_size > h.offset_to_points)
    file.fail("header", "the point data offset " + std::to_string(h.offset_to_points) + " lies inside the " +
                            std::to_string(h.header_size) + "-byte header");
  if (h.offset_to_points > file.size())
    file.fail("header", "the point data offset " + std::to_string(h.offset_to_points) + " is past the end of the " +
                            std::to_string(file.size()) + "-byte file");
  const std::size_t needed = las::recordLength(h.pointFormat());
  if (h.record_length < needed)
    file.fail("header", "point record length " + std::to_string(h.record_length) + " is shorter than the " +
                            std::to_string(needed) + " bytes point format " + std::to_string(h.pointFormat()) +
                            " needs");
  for (int k = 0; k < 3; ++k) {
    const char axis = "XYZ"[k];
    if (!std::isfinite(h.scale[k]) || h.scale[k] == 0.0)
      file.fail("header", std::string(1, axis) + " scale factor " + std::to_string(h.scale[k]) +
                              " cannot give coordinates");
    if (!std::isfinite(h.offset[k]))
      file.fail("header", std::string(1, axis) + " offset is not finite: it cannot give coordinates");
  }
  if (h.header_size < las::headerSize(h.version_minor))
    warnings.push_back("the header is " + std::to_string(h.header_size) + " bytes, less than LAS " + version +
                       "'s " + std::to_string(las::headerSize(h.version_minor)) +
                       "; the fields past it were taken as zero");
  if (las::minimumMinor(h.pointFormat()) > h.version_minor)
    warnings.push_back("point format " + std::to_string(h.pointFormat()) + " is not defined in LAS " + version +
                       "; read as LAS 1." + std::to_string(las::minimumMinor(h.pointFormat())) + " defines it");
  return h;
}

/// The header's point count: LAS 1.4's unless it is zero.
std::uint64_t announcedPoints(const Header& h, std::vector<std::string>& warnings) {
  const std::uint64_t legacy = h.legacy_point_count;
  if (h.point_count != 0 && legacy != 0 && legacy != h.point_count)
    warnings.push_back("the legacy point count " + std::to_string(legacy) + " differs from the LAS 1.4 count " +
                       std::to_string(h.point_count) + "; the 1.4 count was used");
  return h.point_count != 0 ? h.point_count : legacy;
}

/// The points the file can hold: the header's count unless the point block is shorter.
std::uint64_t pointCount(const Header& h, std::uint64_t announced, LasFile& file, std::vector<std::string>& warnings) {
  // EVLRs and internal waveform data follow the points: the block ends where they start.
  std::uint64_t block_end = file.size();
  if (h.evlr_count > 0 && h.evlr_start > h.offset_to_points && h.evlr_start < block_end) block_end = h.evlr_start;
  if ((h.global_encoding & 2) && h.waveform_start > h.offset_to_points && h.waveform_start < block_end)
    block_end = h.waveform_start;
  const std::uint64_t available = (block_end - h.offset_to_points) / h.record_length;
  if (announced <= available) return announced;
  const std::string claim = "the header announces " + std::to_string(announced) + " points of " +
                            std::to_string(h.record_length) + " bytes from byte " +
                            std::to_string(h.offset_to_points);
  // An empty cloud from a file that promised points would only fail later, and less clearly.
  if (available == 0)
    file.fail("point data", claim + ", but the file ends at byte " + std::to_string(block_end) +
                                " with no point record (truncated file?)");
  warnings.push_back(claim + ", but the file holds only " + std::to_string(available) +
                     " complete records (truncated file?): read those");
  return available;
}

/// The laszip VLR of a file whose point format byte flags compressed points.
laz::LaszipVlr laszipVlr(const std::vector<LasVlr>& vlrs, LasFile& file) {
  for (const LasVlr& v : vlrs)
    if (las::isRecord(v, laz::kLaszipUserId, laz::kLaszipRecordId)) {
      laz::LaszipVlr vlr;
      std::string error;
      if (!laz::decodeLaszipVlr(v.data, vlr, error)) file.fail("laszip VLR", error);
      return vlr;
    }
  file.fail("header", "the point format byte flags compressed (LAZ) points, but no laszip VLR says how they are "
                      "compressed");
}

/// Uncompressed records straight from the file, a few MB at a time.
class PlainRecords final : public las::RecordSource {
 public:
  PlainRecords(LasFile& file, const Header& h, std::uint64_t count)
      : file_(file), start_(h.offset_to_points), length_(h.record_length), count_(count),
        batch_(static_cast<std::size_t>(std::min<std::uint64_t>(count, std::max<std::size_t>(1, kChunkBytes / length_)))),
        buffer_(batch_ * length_) {}
  std::size_t next(const std::uint8_t*& records) override {
    if (first_ >= count_) return 0;
    const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(batch_, count_ - first_));
    file_.read(start_ + first_ * length_, buffer_.data(), n * length_, "point " + std::to_string(first_));
    first_ += n;
    records = buffer_.data();
    return n;
  }

 private:
  LasFile& file_;
  std::uint64_t start_;
  std::size_t length_;
  std::uint64_t count_;
  std::size_t batch_;
  std::vector<std::uint8_t> buffer_;
  std::uint64_t first_ = 0;
};

/// The slots of the extra-bytes VLR that fit the record, renamed where they would clash.
std::vector<Slot> extraBytesSlots(const std::vector<LasVlr>& vlrs, const Header& h, const std::vector<Slot>& standard,
                                  LasLayout& layout, std::vector<std::string>& warnings) {
  const std::size_t base = las::recordLength(h.pointFormat());
  const std::size_t room = h.record_length - base;
  las::ExtraBytesLayout eb;
  for (const LasVlr& v : vlrs)
    if (las::isRecord(v, las::kSpecUserId, las::kExtraBytesRecordId)) eb = las::decodeExtraBytes(v.data, warnings);

  std::vector<Slot> slots;
  std::vector<std::string> names;
  for (const Slot& s : standard) names.push_back(s.name);
  for (std::size_t i = 0; i < eb.fields.size(); ++i) {
    LasExtraBytes f = eb.fields[i];
    const std::size_t size = fieldTypeSize(las::extraBytesSlot(f, 0).storage);
    if (eb.starts[i] + size > room) {
      warnings.push_back("extra-bytes field '" + f.name + "' lies past the " + std::to_string(h.record_length) +
                         "-byte point record: skipped");
      continue;
    }
    const std::string original = f.name;
    if (f.name.empty()) f.name = "extra_bytes_" + std::to_string(i);
    while (std::find(names.begin(), names.end(), f.name) != names.end()) f.name += "_extra";
    if (!original.empty() && f.name != original)
      warnings.push_back("extra-bytes field '" + original + "' was renamed '" + f.name + "' (the name was taken)");
    names.push_back(f.name);
    slots.push_back(las::extraBytesSlot(f, base + eb.starts[i]));
    layout.extra_bytes.push_back(std::move(f));
  }
  if (room > eb.length)
    warnings.push_back("skipped " + std::to_string(room - eb.length) + " undescribed byte" +
                       (room - eb.length == 1 ? "" : "s") + " at the end of each point record");
  return slots;
}

/// EVLRs of LAS 1.4, or the waveform data record of LAS 1.3, as far as they lie within the file.
void readExtendedRecords(const Header& h, std::uint64_t points_end, LasFile& file, std::vector<LasVlr>& out,
                         std::vector<std::string>& warnings) {
  std::uint64_t at = 0, count = 0;
  if (h.version_minor >= 4 && h.evlr_count > 0) {
    at = h.evlr_start;
    count = h.evlr_count;
  } else if (h.version_minor == 3 && (h.global_encoding & 2) && h.waveform_start > 0) {
    at = h.waveform_start;
    count = 1;
  }
  if (count == 0) return;
  if (at < points_end) {
    warnings.push_back("the extended VLRs are said to start at byte " + std::to_string(at) +
                       ", inside the point data: they were ignored");
    return;
  }
  for (std::uint64_t i = 0; i < count; ++i) {
    const std::string where = "EVLR " + std::to_string(i);
    if (file.size() - std::min(at, file.size()) < las::kEvlrHeaderSize) {
      warnings.push_back("the header announces " + std::to_string(count) + " extended VLRs but only " +
                         std::to_string(i) + " fit in the file");
      return;
    }
    std::uint8_t head[las::kEvlrHeaderSize];
    file.read(at, head, sizeof head, where);
    std::uint64_t length = 0;
    LasVlr vlr = las::decodeRecordHeader(head, true, length);
    at += las::kEvlrHeaderSize;
    if (length > file.size() - at) {
      warnings.push_back(where + " (" + vlr.user_id + " " + std::to_string(vlr.record_id) + ") announces " +
                         std::to_string(length) + " bytes, past the end of the file: it and any later one were skipped");
      return;
    }
    vlr.data.resize(static_cast<std::size_t>(length));
    if (length > 0) file.read(at, vlr.data.data(), vlr.data.size(), where);
    at += length;
    out.push_back(std::move(vlr));
  }
}

std::string boundsText(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  std::ostringstream s;
  s.precision(12);
  s << "[" << lo.x() << ", " << lo.y() << ", " << lo.z() << "] - [" << hi.x() << ", " << hi.y() << ", " << hi.z()
    << "]";
  return s.str();
}

std::shared_ptr<LasLayout> layoutOf(const Header& h) {
  auto layout = std::make_shared<LasLayout>();
  layout->version_major = h.version_major;
  layout->version_minor = h.version_minor;
  layout->point_format = static_cast<std::uint8_t>(h.pointFormat());
  layout->scale = h.scale;
  layout->offset = h.offset;
  layout->file_source_id = h.file_source_id;
  layout->global_encoding = h.global_encoding;
  layout->project_guid = h.project_guid;
  layout->system_identifier = h.system_identifier;
  return layout;
}

/// The point block, decoded chunk by chunk: points through \p builder, fields one column at a time.
/// Returns the fields and the bounds of the points kept.
std::vector<ScalarField> decodePoints(las::RecordSource& source, const Header& h, std::uint64_t count,
                                      const std::vector<Slot>& slots, CloudBuilder& builder, Bounds& bounds) {
  // A core attribute is materialised at its first value that differs from what the writer would put
  // in its place: all-zero flags and the like cost no memory, and a LAS -> LAS copy is unchanged.
  std::vector<std::vector<double>> values(slots.size());
  std::vector<bool> materialised(slots.size());
  for (std::size_t s = 0; s < slots.size(); ++s) {
    materialised[s] = !slots[s].omitted_when_default;
    if (materialised[s]) reserveLarge(values[s], static_cast<std::size_t>(count));
  }
  const std::size_t length = h.record_length;
  std::vector<double> column;
  std::vector<char> kept;
  std::size_t filled = 0;  // points kept so far
  std::uint64_t first = 0;
  const std::uint8_t* chunk = nullptr;
  for (std::size_t n; (n = source.next(chunk)) > 0; first += n) {
    if (column.size() < n) {
      column.resize(n);
      kept.resize(n);
    }
    std::size_t kept_here = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint8_t* record = chunk + i * length;
      Eigen::Vector3d p;
      for (int k = 0; k < 3; ++k) p[k] = las::loadLE<std::int32_t>(record + 4 * k) * h.scale[k] + h.offset[k];
      kept[i] = builder.add(p, first + i);
      if (!kept[i]) continue;
      ++kept_here;
      bounds.extend(p);
    }
    for (std::size_t s = 0; s < slots.size(); ++s) {
      las::loadColumn(slots[s], chunk, length, n, column.data());
      if (kept_here < n)  // drop the skipped points' values, keeping the order
        for (std::size_t i = 0, j = 0; i < n; ++i)
          if (kept[i]) column[j++] = column[i];
      const double fill = las::defaultValue(slots[s]);
      if (!materialised[s]) {
        if (std::all_of(column.begin(), column.begin() + kept_here, [&](double v) { return v == fill; })) continue;
        materialised[s] = true;
        reserveLarge(values[s], static_cast<std::size_t>(count));
        values[s].assign(filled, fill);
      }
      values[s].insert(values[s].end(), column.begin(), column.begin() + kept_here);
    }
    filled += kept_here;
  }
  std::vector<ScalarField> fields;
  for (std::size_t s = 0; s < slots.size(); ++s)
    if (materialised[s]) fields.push_back(ScalarField{slots[s].name, slots[s].field_type, std::move(values[s])});
  return fields;
}

void checkHeaderBounds(const Header& h, const Bounds& points, std::vector<std::string>& warnings) {
  if (points.empty) return;
  // Writers round the header bounds: half a scale step of slack on each side.
  const Eigen::Array3d slack = h.scale.cwiseAbs().array() * 0.5;
  if (((points.min - h.min).array() < -slack).any() || ((h.max - points.max).array() < -slack).any())
    warnings.push_back("the header bounds " + boundsText(h.min, h.max) + " do not contain the points, which span " +
                       boundsText(points.min, points.max));
}

}  // namespace

PointCloud readLas(const std::string& path, const ReadOptions& options) {
  LasFile file(path);
  std::vector<std::string> warnings;
  const Header h = readHeader(file, warnings);
  std::shared_ptr<LasLayout> layout = layoutOf(h);
  {
    std::vector<std::uint8_t> region(h.offset_to_points - h.header_size);
    if (!region.empty()) file.read(h.header_size, region.data(), region.size(), "VLRs");
    layout->vlrs = las::decodeVlrs(region.data(), region.size(), h.vlr_count, warnings);
  }
  const std::uint64_t announced = announcedPoints(h, warnings);
  std::unique_ptr<las::RecordSource> records;
  std::uint64_t count = 0, points_end = 0;
  if (h.compressed()) {
    auto laz = std::make_unique<laz::LazRecords>(file, h, laszipVlr(layout->vlrs, file), announced, options.threads,
                                                 warnings);
    count = laz->count();
    points_end = laz->dataEnd();
    records = std::move(laz);
  } else {
    count = pointCount(h, announced, file, warnings);
    points_end = h.offset_to_points + count * h.record_length;
    records = std::make_unique<PlainRecords>(file, h, count);
  }
  std::vector<Slot> slots = las::standardSlots(h.pointFormat());
  const std::vector<Slot> extra = extraBytesSlots(layout->vlrs, h, slots, *layout, warnings);
  slots.insert(slots.end(), extra.begin(), extra.end());

  PointCloud cloud;
  reserveLarge(cloud.points, static_cast<std::size_t>(count));
  CloudBuilder builder(cloud, path, options, "point", static_cast<std::size_t>(count));
  Bounds bounds;
  cloud.fields = decodePoints(*records, h, count, slots, builder, bounds);
  readExtendedRecords(h, points_end, file, layout->vlrs, warnings);
  checkHeaderBounds(h, bounds, warnings);

  cloud.source.path = path;
  cloud.source.format = h.compressed() ? "laz" : "las";
  cloud.source.version = las::versionText(h.version_major, h.version_minor);
  cloud.source.double_coordinates = true;
  cloud.source.warnings = std::move(warnings);
  cloud.source.las = std::move(layout);
  builder.finish();
  return cloud;
}

}  // namespace volchange
