#pragma once
// 3-D Morton (Z-order) codes of integer voxel keys, 15 bits per axis (OctoMap's key space minus the
// bit that places our cube). Sorted codes put every octree node's points in one contiguous range, and
// the code's 3-bit digits are OctoMap's child indices (x = 1, y = 2, z = 4).

#include <cstdint>

namespace volchange::detail {

constexpr int kMaxKeyDepth = 15;

/// The bits of \p v (8 at most) two apart: bit i at bit 3 i.
constexpr std::uint32_t spreadByte(std::uint32_t v) {
  std::uint32_t x = 0;
  for (int i = 0; i < 8; ++i) x |= ((v >> i) & 1u) << (3 * i);
  return x;
}

/// spreadByte of every byte: a code in two lookups an axis, where the four shift-and-mask steps took
/// about 12 instructions (every point of both dates is encoded).
struct SpreadTable {
  std::uint32_t bits[256];
  constexpr SpreadTable() : bits() {
    for (std::uint32_t v = 0; v < 256; ++v) bits[v] = spreadByte(v);
  }
};
inline constexpr SpreadTable kSpreadTable{};

inline std::uint64_t spreadBits(std::uint32_t v) {
  return kSpreadTable.bits[v & 0xffu] | (std::uint64_t{kSpreadTable.bits[(v >> 8) & 0x7fu]} << 24);
}

inline std::uint32_t compactBits(std::uint64_t x) {
  x &= 0x249249249249ull;
  x = (x | (x >> 2)) & 0x0c30c30c30c3ull;
  x = (x | (x >> 4)) & 0x00f00f00f00full;
  x = (x | (x >> 8)) & 0x0000ff0000ffull;
  x = (x | (x >> 16)) & 0x7fffull;
  return static_cast<std::uint32_t>(x);
}

inline std::uint64_t mortonEncode(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  return spreadBits(x) | (spreadBits(y) << 1) | (spreadBits(z) << 2);
}

struct VoxelKey {
  std::int32_t x = 0, y = 0, z = 0;
};

inline VoxelKey mortonDecode(std::uint64_t code) {
  return {static_cast<std::int32_t>(compactBits(code)), static_cast<std::int32_t>(compactBits(code >> 1)),
          static_cast<std::int32_t>(compactBits(code >> 2))};
}

/// The code of the ancestor at \p depth of a code at kMaxKeyDepth.
inline std::uint64_t codeAtDepth(std::uint64_t code15, int depth) { return code15 >> (3 * (kMaxKeyDepth - depth)); }

}  // namespace volchange::detail
