// writeLas: the layout is planned first (format, version, scale, offset, which field goes to which
// slot), every coordinate checked against int32, then header, VLRs, points and EVLRs are streamed out.

#include <volchange/common/error.h>
#include <volchange/common/las_io.h>

#include "las_extra_bytes.h"
#include "las_format.h"
#include "las_header.h"
#include "las_vlr.h"
#include "laz_chunk_codec.h"
#include "laz_chunk_table.h"
#include "laz_vlr.h"

#include <volchange/common/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <limits>
#include <ostream>
#include <sstream>

namespace volchange {

namespace {

using las::Slot;

constexpr std::size_t kChunkBytes = 4u << 20;
constexpr double kScanAngleStep = 0.006;  // degrees per unit of LAS 1.4's scan angle

std::string text(double v) {
  std::ostringstream s;
  s.precision(15);
  s << v;
  return s.str();
}

/// Where a slot's values come from: a field (times \p factor, for unit changes) or a constant.
struct Binding {
  Slot slot;
  const ScalarField* field = nullptr;
  double factor = 1.0;
  double constant = 0.0;
  // The slot's stored range, looked up once rather than for every value.
  bool is_float = false;
  double lo = 0.0, hi = 0.0;
  double value(std::size_t i) const { return field ? field->values[i] * factor : constant; }
};

/// Everything about the file decided before a byte is written.
struct Plan {
  int minor = 2;
  int format = 0;
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::vector<Binding> bindings;
  std::vector<LasExtraBytes> extra_bytes;
  std::size_t record_length = 0;
  std::vector<LasVlr> vlrs;
  std::vector<LasVlr> evlrs;
};

bool has(const PointCloud& c, const char* name) { return c.field(name) != nullptr; }
bool hasRgbFields(const PointCloud& c) { return has(c, "red") || has(c, "green") || has(c, "blue"); }

double maxValue(const PointCloud& c, const char* name) {
  const ScalarField* f = c.field(name);
  double m = 0.0;
  if (f)
    for (double v : f->values) m = std::max(m, v);
  return m;
}

/// The smallest format of \p format's family (legacy or 1.4, with or without waveform) that also has
/// the gps_time, RGB and NIR the cloud carries.
int promoteFormat(int format, const PointCloud& c) {
  if (has(c, "nir") && !las::hasNir(format)) format = las::hasWaveform(format) ? 10 : 8;
  if (hasRgbFields(c) && !las::hasRgb(format)) {
    static constexpr int kWithRgb[las::kMaxPointFormat + 1] = {2, 3, 2, 3, 5, 5, 7, 7, 8, 10, 10};
    format = kWithRgb[format];
  }
  if (has(c, "gps_time") && !las::hasGpsTime(format)) format = format == 0 ? 1 : 3;
  return format;
}

/// The rule documented in las_io.h for clouds that did not come from LAS.
int chooseFormat(const PointCloud& c) {
  const bool needs_14 = has(c, "nir") || has(c, "overlap") || has(c, "scanner_channel") ||
                        maxValue(c, "classification") > 31 || maxValue(c, "return_number") > 7 ||
                        maxValue(c, "number_of_returns") > 7 ||
                        c.size() > std::numeric_limits<std::uint32_t>::max();
  const bool rgb = hasRgbFields(c);
  if (needs_14) return has(c, "nir") ? 8 : rgb ? 7 : 6;
  if (has(c, "gps_time")) return rgb ? 3 : 1;
  return rgb ? 2 : 0;
}

Binding bind(const Slot& slot, const PointCloud& c) {
  Binding b;
  b.slot = slot;
  b.field = c.field(slot.name);
  if (!b.field) {
    b.constant = las::defaultValue(slot);
    return b;
  }
  const FieldType t = b.field->type;
  if (slot.name == "scan_angle") {
    // The field's type tells its unit (las_io.h): int16 is 0.006 degree steps, anything else degrees.
    const bool field_in_steps = t == FieldType::Int16;
    const bool slot_in_steps = slot.storage == FieldType::Int16;
    if (field_in_steps && !slot_in_steps) b.factor = kScanAngleStep;
    if (!field_in_steps && slot_in_steps) b.factor = 1.0 / kScanAngleStep;
  }
  if ((slot.name == "red" || slot.name == "green" || slot.name == "blue" || slot.name == "nir") &&
      (t == FieldType::UInt8 || t == FieldType::Int8))
    b.factor = 257.0;  // 0-255 onto 0-65535, 255 -> 65535
  return b;
}

/// The extra-bytes descriptor for a field: the one it was read with when its type is unchanged.
LasExtraBytes describe(const ScalarField& f, const LasLayout* source) {
  if (f.name.size() > 32)
    throw Error("LAS: field '" + f.name + "' has no LAS slot and its name is longer than the 32 characters an "
                "extra-bytes field may have: rename it");
  if (source)
    for (const LasExtraBytes& e : source->extra_bytes)
      if (e.name == f.name && las::extraBytesSlot(e, 0).field_type == f.type) return e;
  LasExtraBytes e;
  e.name = f.name;
  e.data_type = las::dataTypeFor(f.type);
  return e;
}

bool keepVlr(const LasVlr& v, int format) {
  if (las::isRecord(v, las::kSpecUserId, las::kExtraBytesRecordId)) return false;  // regenerated
  if (las::isRecord(v, "laszip encoded", 22204)) return false;                     // points are not compressed
  const bool waveform = v.user_id == las::kSpecUserId && v.record_id >= 100 && v.record_id <= 355;
  const bool waveform_data = las::isRecord(v, las::kSpecUserId, las::kWaveformDataRecordId);
  return las::hasWaveform(format) || !(waveform || waveform_data);
}

void planRecords(const PointCloud& c, const LasLayout* source, Plan& plan) {
  std::vector<Slot> slots = las::standardSlots(plan.format);
  for (const Slot& s : slots) plan.bindings.push_back(bind(s, c));
  std::size_t at = las::recordLength(plan.format);
  for (const ScalarField& f : c.fields) {
    const bool standard =
        std::any_of(slots.begin(), slots.end(), [&](const Slot& s) { return s.name == f.name; });
    if (standard) continue;
    LasExtraBytes e = describe(f, source);
    Binding b;
    b.slot = las::extraBytesSlot(e, at);
    b.field = &f;
    at += fieldTypeSize(b.slot.storage);
    plan.bindings.push_back(b);
    plan.extra_bytes.push_back(std::move(e));
  }
  if (at > std::numeric_limits<std::uint16_t>::max())
    throw Error("LAS: the fields need " + std::to_string(at) + " bytes per point, more than a LAS record holds (65535)");
  plan.record_length = at;
}

void planVlrs(const LasLayout* source, Plan& plan) {
  if (source)
    for (const LasVlr& v : source->vlrs) {
      if (!keepVlr(v, plan.format)) continue;
      const bool extended = v.extended || v.data.size() > std::numeric_limits<std::uint16_t>::max();
      const bool waveform_data = las::isRecord(v, las::kSpecUserId, las::kWaveformDataRecordId);
      if (!extended) {
        plan.vlrs.push_back(v);
      } else if (plan.minor >= 4 || (plan.minor == 3 && waveform_data && plan.evlrs.empty())) {
        plan.evlrs.push_back(v);
        plan.evlrs.back().extended = true;
      } else {
        throw Error("LAS: the record " + v.user_id + " " + std::to_string(v.record_id) + " (" +
                    std::to_string(v.data.size()) + " bytes) needs an extended VLR, which LAS 1." +
                    std::to_string(plan.minor) + " cannot hold");
      }
    }
  if (!plan.extra_bytes.empty()) {
    LasVlr eb;
    eb.user_id = las::kSpecUserId;
    eb.record_id = las::kExtraBytesRecordId;
    eb.description = "Extra Bytes Record";
    eb.data = las::encodeExtraBytes(plan.extra_bytes);
    plan.vlrs.push_back(std::move(eb));
  }
}

Plan planLayout(const PointCloud& c, const WriteOptions& options) {
  for (const ScalarField& f : c.fields)
    if (f.values.size() != c.size())
      throw Error("LAS: field '" + f.name + "' has " + std::to_string(f.values.size()) + " values for " +
                  std::to_string(c.size()) + " points");
  Plan plan;
  const LasLayout* source = c.source.las.get();
  if (source) {
    plan.format = promoteFormat(std::min<int>(source->point_format, las::kMaxPointFormat), c);
    plan.minor = std::max<int>(std::min<int>(source->version_minor, 4), las::minimumMinor(plan.format));
    plan.scale = source->scale;
    plan.offset = source->offset;
  } else {
    plan.format = chooseFormat(c);
    plan.minor = las::minimumMinor(plan.format) == 4 ? 4 : 2;
    plan.scale = Eigen::Vector3d::Constant(options.las_scale);
    plan.offset = c.shift;
  }
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(plan.scale[k]) || plan.scale[k] <= 0.0 || !std::isfinite(plan.offset[k]))
      throw Error("LAS: scale " + text(plan.scale[k]) + " / offset " + text(plan.offset[k]) + " on axis " +
                  "XYZ"[k] + " cannot encode coordinates (the scale must be a positive number)");
  planRecords(c, source, plan);
  if (!source && !plan.extra_bytes.empty()) plan.minor = 4;  // the extra-bytes VLR is LAS 1.4's
  if (plan.minor < 4 && c.size() > std::numeric_limits<std::uint32_t>::max())
    throw Error("LAS: " + std::to_string(c.size()) + " points need LAS 1.4 (older versions count to 2^32-1)");
  planVlrs(source, plan);
  for (Binding& b : plan.bindings) {
    b.is_float = b.slot.storage == FieldType::Float32 || b.slot.storage == FieldType::Float64;
    b.lo = las::slotMinimum(b.slot);
    b.hi = las::slotMaximum(b.slot);
  }
  return plan;
}

/// Global bounds; throws on a NaN or infinite coordinate, which LAS cannot store.
Bounds checkedBounds(const PointCloud& c) {
  Bounds b;
  if (c.empty()) return b;
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(INFINITY), hi = Eigen::Vector3f::Constant(-INFINITY);
  for (std::size_t i = 0; i < c.size(); ++i) {
    const Eigen::Vector3f& p = c.points[i];
    if (!p.allFinite())
      throw Error("LAS: point " + std::to_string(i) + " has a NaN or infinite coordinate, which LAS cannot store");
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  b.extend(lo.cast<double>() + c.shift);
  b.extend(hi.cast<double>() + c.shift);
  return b;
}

bool fitsInt32(const Bounds& b, const Eigen::Vector3d& scale, const Eigen::Vector3d& offset) {
  if (b.empty) return true;
  for (int k = 0; k < 3; ++k) {
    const double lo = std::round((b.min[k] - offset[k]) / scale[k]);
    const double hi = std::round((b.max[k] - offset[k]) / scale[k]);
    if (lo < std::numeric_limits<std::int32_t>::lowest() || hi > std::numeric_limits<std::int32_t>::max()) return false;
  }
  return true;
}

/// An offset that is a round number near the data: the centre rounded to a power of ten a million
/// steps of the scale wide (100 m at 0.1 mm, 10 km at 1 cm, 0.1 degree at 1e-7 degree).
Eigen::Vector3d roundOffset(const Bounds& b, const Eigen::Vector3d& scale) {
  Eigen::Vector3d o;
  for (int k = 0; k < 3; ++k) {
    const double step = std::pow(10.0, std::floor(std::log10(scale[k] * 1e6)));
    o[k] = std::round(0.5 * (b.min[k] + b.max[k]) / step) * step;
  }
  return o;
}

void fitOffset(const Bounds& bounds, Plan& plan) {
  if (fitsInt32(bounds, plan.scale, plan.offset)) return;
  plan.offset = roundOffset(bounds, plan.scale);
  if (fitsInt32(bounds, plan.scale, plan.offset)) return;
  const Eigen::Vector3d extent = bounds.max - bounds.min;
  int k = 0;
  (extent.array() / plan.scale.array()).maxCoeff(&k);
  throw Error("LAS: the coordinates span " + text(extent[k]) + " on axis " + "XYZ"[k] + ", more than int32 holds at scale " +
              text(plan.scale[k]) + " (" + text(plan.scale[k] * 4294967295.0) + "): use a coarser LAS scale");
}

std::int32_t quantize(double global, int k, const Plan& plan) {
  return static_cast<std::int32_t>(std::round((global - plan.offset[k]) / plan.scale[k]));
}

las::Header makeHeader(const PointCloud& c, const Bounds& bounds, const Plan& plan) {
  const LasLayout* source = c.source.las.get();
  las::Header h;
  h.version_major = 1;
  h.version_minor = static_cast<std::uint8_t>(plan.minor);
  if (source) {
    h.file_source_id = source->file_source_id;
    h.global_encoding = source->global_encoding & 0x1f;  // bits 5-15 are reserved
    h.project_guid = source->project_guid;
    h.system_identifier = source->system_identifier;
  }
  if (h.system_identifier.empty()) h.system_identifier = "OTHER";
  h.generating_software = "volchange";
  if (plan.format >= 6) h.global_encoding |= 16;  // LAS 1.4 requires a WKT CRS for formats 6-10
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  h.creation_day = static_cast<std::uint16_t>(utc.tm_yday + 1);
  h.creation_year = static_cast<std::uint16_t>(utc.tm_year + 1900);

  std::size_t offset = las::headerSize(plan.minor);
  for (const LasVlr& v : plan.vlrs) offset += las::recordSize(v);
  if (plan.minor == 0) offset += 2;  // LAS 1.0's point data start signature
  if (offset > std::numeric_limits<std::uint32_t>::max()) throw Error("LAS: the VLRs exceed 4 GiB");
  h.offset_to_points = static_cast<std::uint32_t>(offset);
  h.vlr_count = static_cast<std::uint32_t>(plan.vlrs.size());
  h.point_format_byte = static_cast<std::uint8_t>(plan.format);
  h.record_length = static_cast<std::uint16_t>(plan.record_length);
  h.scale = plan.scale;
  h.offset = plan.offset;
  if (!bounds.empty)
    for (int k = 0; k < 3; ++k) {
      h.min[k] = quantize(bounds.min[k], k, plan) * plan.scale[k] + plan.offset[k];
      h.max[k] = quantize(bounds.max[k], k, plan) * plan.scale[k] + plan.offset[k];
    }

  std::array<std::uint64_t, 15> by_return{};
  const auto rn = std::find_if(plan.bindings.begin(), plan.bindings.end(),
                               [](const Binding& b) { return b.slot.name == "return_number"; });
  for (std::size_t i = 0; i < c.size(); ++i) {
    const double r = std::round(rn->value(i));
    if (r >= 1 && r <= 15) ++by_return[static_cast<std::size_t>(r) - 1];
  }
  const std::uint64_t n = c.size();
  // LAS 1.4 keeps the legacy counts zero where they cannot tell the truth (formats 6-10, > 2^32-1 points).
  if (plan.format < 6 && n <= std::numeric_limits<std::uint32_t>::max()) {
    h.legacy_point_count = static_cast<std::uint32_t>(n);
    for (int r = 0; r < 5; ++r) h.legacy_points_by_return[r] = static_cast<std::uint32_t>(by_return[r]);
  }
  h.point_count = n;
  h.points_by_return = by_return;

  std::uint64_t at = h.offset_to_points + n * plan.record_length;
  if (plan.minor >= 4 && !plan.evlrs.empty()) {
    h.evlr_start = at;
    h.evlr_count = static_cast<std::uint32_t>(plan.evlrs.size());
  }
  h.global_encoding &= static_cast<std::uint16_t>(~2u);
  for (const LasVlr& v : plan.evlrs) {
    if (las::isRecord(v, las::kSpecUserId, las::kWaveformDataRecordId)) {
      h.waveform_start = at;
      h.global_encoding |= 2;  // waveform data packets are in this file
    }
    at += las::recordSize(v);
  }
  return h;
}

[[noreturn]] void valueDoesNotFit(const Binding& b, std::size_t i, int format) {
  const ScalarField& f = *b.field;
  throw Error("LAS: field '" + f.name + "' of point " + std::to_string(i) + " is " + text(f.values[i]) +
              ", which point format " + std::to_string(format) + " cannot store (range " +
              text((las::slotMinimum(b.slot) * b.slot.scale + b.slot.offset) / b.factor) + " to " +
              text((las::slotMaximum(b.slot) * b.slot.scale + b.slot.offset) / b.factor) + ")");
}

void encodePoint(const PointCloud& c, std::size_t i, const Plan& plan, std::uint8_t* record) {
  const Eigen::Vector3d g = c.global(i);
  for (int k = 0; k < 3; ++k) las::storeLE(record + 4 * k, quantize(g[k], k, plan));
  for (const Binding& b : plan.bindings) {
    double stored = (b.value(i) - b.slot.offset) / b.slot.scale;
    if (!b.is_float) {
      stored = std::round(stored);
      if (!(stored >= b.lo && stored <= b.hi)) valueDoesNotFit(b, i, plan.format);
    }
    las::storeSlot(b.slot, stored, record);
  }
}

void put(std::ostream& out, const std::vector<std::uint8_t>& bytes) {
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

/// The point records compressed as LAZ: the chunk table offset, the chunks of kDefaultChunkSize points
/// (compressed on several threads), then the chunk table. \p data_start: the file offset of the result.
std::vector<std::uint8_t> compressPoints(const PointCloud& cloud, const Plan& plan, const laz::LaszipVlr& vlr,
                                         std::uint64_t data_start) {
  const std::size_t length = plan.record_length;
  const std::size_t per_chunk = vlr.chunk_size;
  const std::size_t chunks = (cloud.size() + per_chunk - 1) / per_chunk;
  std::vector<std::vector<std::uint8_t>> compressed(chunks);
  parallelForEach(chunks, 1, 0, [&](std::size_t c) {
    const std::size_t first = c * per_chunk, n = std::min(per_chunk, cloud.size() - first);
    std::vector<std::uint8_t> records(n * length, 0);
    for (std::size_t i = 0; i < n; ++i) encodePoint(cloud, first + i, plan, records.data() + i * length);
    laz::ChunkEncoder(vlr, length).encode(records.data(), n, compressed[c]);
  });
  std::vector<std::uint8_t> data(8);
  std::vector<laz::ChunkEntry> entries;
  for (std::size_t c = 0; c < chunks; ++c) {
    entries.push_back({std::min<std::uint64_t>(per_chunk, cloud.size() - c * per_chunk), compressed[c].size()});
    data.insert(data.end(), compressed[c].begin(), compressed[c].end());
    std::vector<std::uint8_t>().swap(compressed[c]);
  }
  las::storeLE(data.data(), static_cast<std::int64_t>(data_start + data.size()));
  const std::vector<std::uint8_t> table = laz::encodeChunkTable(entries, false);
  data.insert(data.end(), table.begin(), table.end());
  return data;
}

void writeLasOrLaz(std::ostream& out, const PointCloud& cloud, const WriteOptions& options, bool laz) {
  Plan plan = planLayout(cloud, options);
  laz::LaszipVlr laszip;
  if (laz) {
    laszip = laz::laszipVlrFor(plan.format, plan.record_length - las::recordLength(plan.format));
    if (laszip.items.empty())
      throw Error("LAZ: point format " + std::to_string(plan.format) +
                  " (waveform packets) cannot be written as LAZ yet: write .las, or a cloud without waveform fields");
    LasVlr v;
    v.user_id = laz::kLaszipUserId;
    v.record_id = laz::kLaszipRecordId;
    v.description = "laszip compression";
    v.data = laz::encodeLaszipVlr(laszip);
    plan.vlrs.push_back(std::move(v));
  }
  const Bounds bounds = checkedBounds(cloud);
  fitOffset(bounds, plan);
  las::Header header = makeHeader(cloud, bounds, plan);
  std::vector<std::uint8_t> points;
  if (laz) {
    header.point_format_byte |= 0x80;  // compressed records (LASzip's flag)
    points = compressPoints(cloud, plan, laszip, header.offset_to_points);
    if (header.evlr_count > 0) header.evlr_start = header.offset_to_points + points.size();
  }

  std::vector<std::uint8_t> bytes(las::headerSize(plan.minor));
  las::encodeHeader(header, bytes.data());
  for (const LasVlr& v : plan.vlrs) las::appendRecord(v, bytes);
  if (plan.minor == 0) {
    bytes.push_back(0xCC);
    bytes.push_back(0xDD);
  }
  put(out, bytes);

  if (laz) {
    put(out, points);
  } else {
    const std::size_t length = plan.record_length;
    const std::size_t chunk_points = std::max<std::size_t>(1, kChunkBytes / length);
    for (std::size_t first = 0; first < cloud.size(); first += chunk_points) {
      const std::size_t n = std::min(chunk_points, cloud.size() - first);
      bytes.assign(n * length, 0);
      for (std::size_t i = 0; i < n; ++i) encodePoint(cloud, first + i, plan, bytes.data() + i * length);
      put(out, bytes);
    }
  }

  bytes.clear();
  for (const LasVlr& v : plan.evlrs) las::appendRecord(v, bytes);
  put(out, bytes);
  if (!out) throw Error(laz ? "LAZ: write failed" : "LAS: write failed");
}

}  // namespace

void writeLas(std::ostream& out, const PointCloud& cloud, const WriteOptions& options) {
  writeLasOrLaz(out, cloud, options, false);
}

void writeLaz(std::ostream& out, const PointCloud& cloud, const WriteOptions& options) {
  writeLasOrLaz(out, cloud, options, true);
}

}  // namespace volchange
