#pragma once
// 3-D Morton (Z-order) codes of integer voxel keys, 15 bits per axis (OctoMap's key space minus the
// bit that places our cube). Sorted codes put every octree node's points in one contiguous range, and
// the code's 3-bit digits are OctoMap's child indices (x = 1, y = 2, z = 4).

#include <cstdint>

namespace volchange::detail {

constexpr int kMaxKeyDepth = 15;

inline std::uint64_t spreadBits(std::uint32_t v) {
  std::uint64_t x = v & 0x7fffu;
  x = (x | (x << 16)) & 0x0000ff0000ffull;
  x = (x | (x << 8)) & 0x00f00f00f00full;
  x = (x | (x << 4)) & 0x0c30c30c30c3ull;
  x = (x | (x << 2)) & 0x249249249249ull;
  return x;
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
