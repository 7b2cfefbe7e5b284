#include "las_extra_bytes.h"

#include <cmath>

namespace volchange::las {

namespace {

using FT = FieldType;

// Data types 1-10, in the order the specification numbers them.
constexpr FT kStorage[10] = {FT::UInt8, FT::Int8,  FT::UInt16, FT::Int16,   FT::UInt32,
                             FT::Int32, FT::UInt64, FT::Int64, FT::Float32, FT::Float64};

FT storageOf(std::uint8_t data_type) { return kStorage[data_type - 1]; }

// no_data, min and max are "anytype": int64, uint64 or double as the data type is signed, unsigned or float.
double loadAnyType(const std::uint8_t* p, FT storage) {
  switch (storage) {
    case FT::Float32:
    case FT::Float64: return loadLE<double>(p);
    case FT::Int8:
    case FT::Int16:
    case FT::Int32:
    case FT::Int64: return static_cast<double>(loadLE<std::int64_t>(p));
    default: return static_cast<double>(loadLE<std::uint64_t>(p));
  }
}

void storeAnyType(std::uint8_t* p, FT storage, double value) {
  switch (storage) {
    case FT::Float32:
    case FT::Float64: storeLE(p, value); return;
    case FT::Int8:
    case FT::Int16:
    case FT::Int32:
    case FT::Int64: storeLE(p, static_cast<std::int64_t>(value)); return;
    default: storeLE(p, static_cast<std::uint64_t>(value)); return;
  }
}

constexpr std::uint8_t kNoDataBit = 1, kScaleBit = 8, kOffsetBit = 16;

}  // namespace

std::uint8_t dataTypeFor(FieldType type) {
  for (std::uint8_t t = 1; t <= 10; ++t)
    if (kStorage[t - 1] == type) return t;
  return 10;
}

Slot extraBytesSlot(const LasExtraBytes& field, std::size_t byte) {
  Slot s;
  s.name = field.name;
  s.storage = storageOf(field.data_type);
  s.field_type = field.has_scale || field.has_offset ? FT::Float64 : s.storage;
  s.byte = byte;
  s.scale = field.has_scale ? field.scale : 1.0;
  s.offset = field.has_offset ? field.offset : 0.0;
  return s;
}

ExtraBytesLayout decodeExtraBytes(const std::vector<std::uint8_t>& data, std::vector<std::string>& warnings) {
  ExtraBytesLayout layout;
  if (data.size() % kExtraBytesDescriptorSize != 0)
    warnings.push_back("the extra-bytes VLR is " + std::to_string(data.size()) +
                       " bytes, not a multiple of 192: its incomplete last descriptor was ignored");
  const std::size_t count = data.size() / kExtraBytesDescriptorSize;
  for (std::size_t d = 0; d < count; ++d) {
    const std::uint8_t* e = data.data() + d * kExtraBytesDescriptorSize;
    const std::uint8_t type = e[2], options = e[3];
    const std::string name = loadText(e + 4, 32);
    if (type == 0) {
      // Undocumented bytes: the options byte holds their number.
      warnings.push_back("skipped " + std::to_string(options) + " undocumented extra byte" +
                         (options == 1 ? "" : "s") + " per point ('" + name + "')");
      layout.length += options;
      continue;
    }
    if (type > 30) {
      warnings.push_back("extra-bytes field '" + name + "' has the reserved data type " + std::to_string(type) +
                         ": it and the fields after it were skipped");
      break;
    }
    const std::uint8_t base = static_cast<std::uint8_t>((type - 1) % 10 + 1);
    const int elements = (type - 1) / 10 + 1;  // types 11-30: arrays of 2 or 3 of the base type
    const FT storage = storageOf(base);
    for (int k = 0; k < elements; ++k) {
      LasExtraBytes f;
      f.name = elements == 1 ? name : name + "_" + std::to_string(k);
      f.data_type = base;
      f.description = loadText(e + 160, 32);
      f.has_no_data = (options & kNoDataBit) != 0;
      f.no_data = f.has_no_data ? loadAnyType(e + 40 + 8 * k, storage) : 0.0;
      f.has_scale = (options & kScaleBit) != 0;
      f.scale = f.has_scale ? loadLE<double>(e + 112 + 8 * k) : 1.0;
      f.has_offset = (options & kOffsetBit) != 0;
      f.offset = f.has_offset ? loadLE<double>(e + 136 + 8 * k) : 0.0;
      if (f.has_scale && (!std::isfinite(f.scale) || f.scale == 0.0)) {
        warnings.push_back("extra-bytes field '" + f.name + "' has the scale " + std::to_string(f.scale) +
                           ": read unscaled");
        f.has_scale = false;
        f.scale = 1.0;
      }
      if (f.has_offset && !std::isfinite(f.offset)) {
        warnings.push_back("extra-bytes field '" + f.name + "' has a non-finite offset: read without it");
        f.has_offset = false;
        f.offset = 0.0;
      }
      layout.fields.push_back(std::move(f));
      layout.starts.push_back(layout.length);
      layout.length += fieldTypeSize(storage);
    }
  }
  return layout;
}

std::vector<std::uint8_t> encodeExtraBytes(const std::vector<LasExtraBytes>& fields) {
  std::vector<std::uint8_t> data(fields.size() * kExtraBytesDescriptorSize, 0);
  for (std::size_t d = 0; d < fields.size(); ++d) {
    const LasExtraBytes& f = fields[d];
    std::uint8_t* e = data.data() + d * kExtraBytesDescriptorSize;
    e[2] = f.data_type;
    e[3] = static_cast<std::uint8_t>((f.has_no_data ? kNoDataBit : 0) | (f.has_scale ? kScaleBit : 0) |
                                     (f.has_offset ? kOffsetBit : 0));
    storeText(e + 4, 32, f.name);
    if (f.has_no_data) storeAnyType(e + 40, storageOf(f.data_type), f.no_data);
    if (f.has_scale) storeLE(e + 112, f.scale);
    if (f.has_offset) storeLE(e + 136, f.offset);
    storeText(e + 160, 32, f.description);
  }
  return data;
}

}  // namespace volchange::las
