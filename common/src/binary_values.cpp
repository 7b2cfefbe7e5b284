#include "binary_values.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace volchange {

namespace {
template <typename T>
T load(const char* src, bool swap) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, src, sizeof(T));
  if (swap) std::reverse(bytes, bytes + sizeof(T));
  T v;
  std::memcpy(&v, bytes, sizeof(T));
  return v;
}

template <typename T>
void store(char* dst, T v, bool swap) {
  std::memcpy(dst, &v, sizeof(T));
  if (swap) std::reverse(dst, dst + sizeof(T));
}

template <typename T>
T toInteger(double value) {
  if (std::isnan(value)) return 0;
  // Clamping in double is exact for the bounds up to 32 bits and rounds harmlessly for 64 bits.
  const double lo = static_cast<double>(std::numeric_limits<T>::lowest());
  const double hi = static_cast<double>(std::numeric_limits<T>::max());
  const double r = std::round(value);
  if (r <= lo) return std::numeric_limits<T>::lowest();
  if (r >= hi) return std::numeric_limits<T>::max();
  return static_cast<T>(r);
}
}  // namespace

double decodeValue(const char* src, FieldType type, bool swap) {
  switch (type) {
    case FieldType::Int8: return load<std::int8_t>(src, swap);
    case FieldType::UInt8: return load<std::uint8_t>(src, swap);
    case FieldType::Int16: return load<std::int16_t>(src, swap);
    case FieldType::UInt16: return load<std::uint16_t>(src, swap);
    case FieldType::Int32: return load<std::int32_t>(src, swap);
    case FieldType::UInt32: return load<std::uint32_t>(src, swap);
    case FieldType::Int64: return static_cast<double>(load<std::int64_t>(src, swap));
    case FieldType::UInt64: return static_cast<double>(load<std::uint64_t>(src, swap));
    case FieldType::Float32: return load<float>(src, swap);
    case FieldType::Float64: return load<double>(src, swap);
  }
  return 0.0;
}

void encodeValue(char* dst, double value, FieldType type, bool swap) {
  switch (type) {
    case FieldType::Int8: store(dst, toInteger<std::int8_t>(value), swap); return;
    case FieldType::UInt8: store(dst, toInteger<std::uint8_t>(value), swap); return;
    case FieldType::Int16: store(dst, toInteger<std::int16_t>(value), swap); return;
    case FieldType::UInt16: store(dst, toInteger<std::uint16_t>(value), swap); return;
    case FieldType::Int32: store(dst, toInteger<std::int32_t>(value), swap); return;
    case FieldType::UInt32: store(dst, toInteger<std::uint32_t>(value), swap); return;
    case FieldType::Int64: store(dst, toInteger<std::int64_t>(value), swap); return;
    case FieldType::UInt64: store(dst, toInteger<std::uint64_t>(value), swap); return;
    case FieldType::Float32: store(dst, static_cast<float>(value), swap); return;
    case FieldType::Float64: store(dst, value, swap); return;
  }
}

}  // namespace volchange
