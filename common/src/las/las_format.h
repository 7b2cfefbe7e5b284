#pragma once
// The fixed facts of the ASPRS LAS 1.0-1.4 specifications that reader and writer share: header and
// record sizes, and where each attribute of a point record lives. Private to volchange_common.

#include <volchange/common/point_cloud.h>

#include "../binary_values.h"

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

namespace volchange::las {

constexpr int kMaxPointFormat = 10;
constexpr std::size_t kVlrHeaderSize = 54;
constexpr std::size_t kEvlrHeaderSize = 60;
constexpr std::size_t kExtraBytesDescriptorSize = 192;
constexpr std::size_t kMinHeaderSize = 227;  // LAS 1.0-1.2
constexpr std::uint16_t kExtraBytesRecordId = 4;
constexpr std::uint16_t kWaveformDataRecordId = 65535;
const char* const kSpecUserId = "LASF_Spec";

/// Bytes of the public header block LAS 1.minor defines: 227, 235 (1.3) or 375 (1.4).
std::size_t headerSize(int minor);
/// Bytes of a record of \p format before any extra bytes: 20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67.
std::size_t recordLength(int format);
/// The least minor version (of 1.x) that defines \p format.
int minimumMinor(int format);

inline bool isExtendedFormat(int format) { return format >= 6; }
inline bool hasGpsTime(int format) { return format != 0 && format != 2; }
inline bool hasRgb(int format) { return format == 2 || format == 3 || format == 5 || format == 7 || format == 8 || format == 10; }
inline bool hasNir(int format) { return format == 8 || format == 10; }
inline bool hasWaveform(int format) { return format == 4 || format == 5 || format == 9 || format == 10; }

/// One attribute of a point record: where its bytes are and how they become a field value,
/// value = bits * scale + offset. \p bit_count 0 means the whole stored value.
struct Slot {
  std::string name;
  FieldType storage = FieldType::UInt8;   // how the bytes are stored
  FieldType field_type = FieldType::UInt8;  // the type of the ScalarField read from it
  std::size_t byte = 0;
  int bit_shift = 0;
  int bit_count = 0;
  double scale = 1.0;
  double offset = 0.0;
  /// The attributes every format has (intensity, returns, flags, class, angle, user data, source):
  /// a reader may leave them out when every value is the default. A format's own attributes
  /// (gps_time, RGB, NIR, waveform) and extra bytes say by their presence that the data has them.
  bool omitted_when_default = false;
};

/// The standard attributes of \p format (everything but X, Y, Z, which are at bytes 0, 4, 8).
std::vector<Slot> standardSlots(int format);

/// The value a writer stores for a slot the cloud has no field for: 1 for return_number and
/// number_of_returns (a single return), 0 for everything else.
double defaultValue(const Slot& slot);

/// The smallest and largest stored integer a slot takes ([-inf, inf] for float storage).
double slotMinimum(const Slot& slot);
double slotMaximum(const Slot& slot);

/// The slot's values in \p n records of \p stride bytes from \p records, bits extracted and the slot's
/// scale and offset applied, to out[0, n). One slot at a time, so the type switch stays out of the loop.
void loadColumn(const Slot& slot, const std::uint8_t* records, std::size_t stride, std::size_t n, double* out);
/// Stores \p stored, which must already be within [slotMinimum, slotMaximum] and integral for integer
/// slots, into a record whose bytes at the slot are zero or hold only other bit fields.
void storeSlot(const Slot& slot, double stored, std::uint8_t* record);

/// "1.2"-style text.
std::string versionText(int major, int minor);

/// A fixed-size text field: up to its first NUL / zero-padded (cut to \p n bytes).
std::string loadText(const std::uint8_t* p, std::size_t n);
void storeText(std::uint8_t* p, std::size_t n, const std::string& text);

/// Little-endian integers and IEEE floats of the header and VLRs, byte by byte, on any host.
template <typename T>
using SameSizeUnsigned = std::conditional_t<
    sizeof(T) == 1, std::uint8_t,
    std::conditional_t<sizeof(T) == 2, std::uint16_t, std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>>;

template <typename T>
T loadLE(const std::uint8_t* p) {
  SameSizeUnsigned<T> bits = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) bits |= static_cast<SameSizeUnsigned<T>>(p[i]) << (8 * i);
  T v;
  std::memcpy(&v, &bits, sizeof(T));
  return v;
}

template <typename T>
void storeLE(std::uint8_t* p, T v) {
  SameSizeUnsigned<T> bits;
  std::memcpy(&bits, &v, sizeof(T));
  for (std::size_t i = 0; i < sizeof(T); ++i) p[i] = static_cast<std::uint8_t>(bits >> (8 * i));
}

}  // namespace volchange::las
