#include "las_format.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace volchange::las {

std::size_t headerSize(int minor) { return minor >= 4 ? 375 : minor == 3 ? 235 : kMinHeaderSize; }

std::size_t recordLength(int format) {
  static constexpr std::size_t kLength[kMaxPointFormat + 1] = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};
  return kLength[format];
}

int minimumMinor(int format) {
  if (format >= 6) return 4;
  if (format >= 4) return 3;
  if (format >= 2) return 2;
  return 0;
}

namespace {

using FT = FieldType;

Slot bits(const char* name, std::size_t byte, int shift, int count) {
  return {name, FT::UInt8, FT::UInt8, byte, shift, count};
}
Slot whole(const char* name, FT type, std::size_t byte) { return {name, type, type, byte, 0, 0}; }

void addWaveform(std::vector<Slot>& s, std::size_t at) {
  s.push_back(whole("wave_packet_descriptor_index", FT::UInt8, at));
  s.push_back(whole("waveform_data_offset", FT::UInt64, at + 1));
  s.push_back(whole("waveform_packet_size", FT::UInt32, at + 9));
  s.push_back(whole("return_point_waveform_location", FT::Float32, at + 13));
  s.push_back(whole("waveform_xt", FT::Float32, at + 17));
  s.push_back(whole("waveform_yt", FT::Float32, at + 21));
  s.push_back(whole("waveform_zt", FT::Float32, at + 25));
}

void addRgb(std::vector<Slot>& s, std::size_t at) {
  s.push_back(whole("red", FT::UInt16, at));
  s.push_back(whole("green", FT::UInt16, at + 2));
  s.push_back(whole("blue", FT::UInt16, at + 4));
}

std::vector<Slot> legacySlots(int format) {
  std::vector<Slot> s = {
      whole("intensity", FT::UInt16, 12),
      bits("return_number", 14, 0, 3),
      bits("number_of_returns", 14, 3, 3),
      bits("scan_direction_flag", 14, 6, 1),
      bits("edge_of_flight_line", 14, 7, 1),
      bits("classification", 15, 0, 5),
      bits("synthetic", 15, 5, 1),
      bits("key_point", 15, 6, 1),
      bits("withheld", 15, 7, 1),
      whole("scan_angle", FT::Int8, 16),
      whole("user_data", FT::UInt8, 17),
      whole("point_source_id", FT::UInt16, 18),
  };
  for (Slot& core : s) core.omitted_when_default = true;
  if (hasGpsTime(format)) s.push_back(whole("gps_time", FT::Float64, 20));
  if (format == 2) addRgb(s, 20);
  if (format == 3 || format == 5) addRgb(s, 28);
  if (format == 4) addWaveform(s, 28);
  if (format == 5) addWaveform(s, 34);
  return s;
}

std::vector<Slot> extendedSlots(int format) {
  std::vector<Slot> s = {
      whole("intensity", FT::UInt16, 12),
      bits("return_number", 14, 0, 4),
      bits("number_of_returns", 14, 4, 4),
      bits("synthetic", 15, 0, 1),
      bits("key_point", 15, 1, 1),
      bits("withheld", 15, 2, 1),
      bits("overlap", 15, 3, 1),
      bits("scanner_channel", 15, 4, 2),
      bits("scan_direction_flag", 15, 6, 1),
      bits("edge_of_flight_line", 15, 7, 1),
      whole("classification", FT::UInt8, 16),
      whole("user_data", FT::UInt8, 17),
      whole("scan_angle", FT::Int16, 18),
      whole("point_source_id", FT::UInt16, 20),
  };
  for (Slot& core : s) core.omitted_when_default = true;
  s.push_back(whole("gps_time", FT::Float64, 22));
  if (hasRgb(format)) addRgb(s, 30);
  if (hasNir(format)) s.push_back(whole("nir", FT::UInt16, 36));
  if (format == 9) addWaveform(s, 30);
  if (format == 10) addWaveform(s, 38);
  return s;
}

bool isFloat(FT t) { return t == FT::Float32 || t == FT::Float64; }

}  // namespace

std::vector<Slot> standardSlots(int format) { return isExtendedFormat(format) ? extendedSlots(format) : legacySlots(format); }

double defaultValue(const Slot& slot) {
  return slot.name == "return_number" || slot.name == "number_of_returns" ? 1.0 : 0.0;
}

double slotMinimum(const Slot& slot) {
  if (slot.bit_count > 0) return 0.0;
  switch (slot.storage) {
    case FT::Int8: return std::numeric_limits<std::int8_t>::lowest();
    case FT::Int16: return std::numeric_limits<std::int16_t>::lowest();
    case FT::Int32: return std::numeric_limits<std::int32_t>::lowest();
    case FT::Int64: return static_cast<double>(std::numeric_limits<std::int64_t>::lowest());
    case FT::Float32:
    case FT::Float64: return -std::numeric_limits<double>::infinity();
    default: return 0.0;
  }
}

double slotMaximum(const Slot& slot) {
  if (slot.bit_count > 0) return static_cast<double>((1u << slot.bit_count) - 1u);
  switch (slot.storage) {
    case FT::Int8: return std::numeric_limits<std::int8_t>::max();
    case FT::UInt8: return std::numeric_limits<std::uint8_t>::max();
    case FT::Int16: return std::numeric_limits<std::int16_t>::max();
    case FT::UInt16: return std::numeric_limits<std::uint16_t>::max();
    case FT::Int32: return std::numeric_limits<std::int32_t>::max();
    case FT::UInt32: return std::numeric_limits<std::uint32_t>::max();
    // The largest doubles below 2^63 and 2^64: a value that rounds up to 2^63 would not fit.
    case FT::Int64: return std::nextafter(9223372036854775808.0, 0.0);
    case FT::UInt64: return std::nextafter(18446744073709551616.0, 0.0);
    case FT::Float32:
    case FT::Float64: return std::numeric_limits<double>::infinity();
  }
  return 0.0;
}

namespace {
template <typename T>
void loadTyped(const Slot& slot, const std::uint8_t* at, std::size_t stride, std::size_t n, double* out) {
  for (std::size_t i = 0; i < n; ++i, at += stride) out[i] = static_cast<double>(loadLE<T>(at)) * slot.scale + slot.offset;
}
}  // namespace

void loadColumn(const Slot& slot, const std::uint8_t* records, std::size_t stride, std::size_t n, double* out) {
  const std::uint8_t* at = records + slot.byte;
  if (slot.bit_count > 0) {
    const unsigned mask = (1u << slot.bit_count) - 1u;
    for (std::size_t i = 0; i < n; ++i, at += stride) out[i] = static_cast<double>((*at >> slot.bit_shift) & mask);
    return;
  }
  switch (slot.storage) {
    case FT::Int8: return loadTyped<std::int8_t>(slot, at, stride, n, out);
    case FT::UInt8: return loadTyped<std::uint8_t>(slot, at, stride, n, out);
    case FT::Int16: return loadTyped<std::int16_t>(slot, at, stride, n, out);
    case FT::UInt16: return loadTyped<std::uint16_t>(slot, at, stride, n, out);
    case FT::Int32: return loadTyped<std::int32_t>(slot, at, stride, n, out);
    case FT::UInt32: return loadTyped<std::uint32_t>(slot, at, stride, n, out);
    case FT::Int64: return loadTyped<std::int64_t>(slot, at, stride, n, out);
    case FT::UInt64: return loadTyped<std::uint64_t>(slot, at, stride, n, out);
    case FT::Float32: return loadTyped<float>(slot, at, stride, n, out);
    case FT::Float64: return loadTyped<double>(slot, at, stride, n, out);
  }
}

void storeSlot(const Slot& slot, double stored, std::uint8_t* record) {
  std::uint8_t* at = record + slot.byte;
  if (slot.bit_count > 0) {
    *at = static_cast<std::uint8_t>(*at | (static_cast<unsigned>(stored) << slot.bit_shift));
    return;
  }
  encodeValue(reinterpret_cast<char*>(at), isFloat(slot.storage) ? stored : std::round(stored), slot.storage,
              kHostBigEndian);
}

std::string loadText(const std::uint8_t* p, std::size_t n) {
  const auto* end = std::find(p, p + n, std::uint8_t{0});
  return std::string(reinterpret_cast<const char*>(p), static_cast<std::size_t>(end - p));
}

void storeText(std::uint8_t* p, std::size_t n, const std::string& text) {
  std::fill(p, p + n, std::uint8_t{0});
  std::copy_n(text.begin(), std::min(n, text.size()), p);
}

std::string versionText(int major, int minor) { return std::to_string(major) + "." + std::to_string(minor); }

}  // namespace volchange::las
