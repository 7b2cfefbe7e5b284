#include "voxel_components.h"

#include "morton_code.h"

#include <algorithm>
#include <numeric>

namespace volchange::detail {

namespace {
std::uint32_t findRoot(std::vector<std::uint32_t>& parent, std::uint32_t i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}
}  // namespace

std::vector<std::uint32_t> connectedComponents26(const std::vector<std::uint64_t>& codes) {
  std::vector<std::uint32_t> parent(codes.size());
  std::iota(parent.begin(), parent.end(), 0u);
  for (std::size_t i = 0; i < codes.size(); ++i) {
    const VoxelKey k = mortonDecode(codes[i]);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const int x = k.x + dx, y = k.y + dy, z = k.z + dz;
          if ((dx | dy | dz) == 0 || x < 0 || y < 0 || z < 0) continue;
          const std::uint64_t n = mortonEncode(static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(y),
                                               static_cast<std::uint32_t>(z));
          if (n >= codes[i]) continue;  // each pair once: the neighbour with the smaller code joins
          const auto it = std::lower_bound(codes.begin(), codes.end(), n);
          if (it == codes.end() || *it != n) continue;
          const std::uint32_t a = findRoot(parent, static_cast<std::uint32_t>(i));
          const std::uint32_t b = findRoot(parent, static_cast<std::uint32_t>(it - codes.begin()));
          if (a != b) parent[std::max(a, b)] = std::min(a, b);
        }
  }
  std::vector<std::uint32_t> id(codes.size());
  std::vector<std::uint32_t> root_id(codes.size(), UINT32_MAX);
  std::uint32_t next = 0;
  for (std::size_t i = 0; i < codes.size(); ++i) {
    const std::uint32_t r = findRoot(parent, static_cast<std::uint32_t>(i));
    if (root_id[r] == UINT32_MAX) root_id[r] = next++;
    id[i] = root_id[r];
  }
  return id;
}

}  // namespace volchange::detail
