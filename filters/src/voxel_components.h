#pragma once
// 26-connected components of a set of voxels given by their Morton codes.

#include <cstdint>
#include <vector>

namespace volchange::detail {

/// \p codes: sorted, unique Morton codes of voxels of one depth. Returns one component id per voxel,
/// ids numbered 0, 1, ... in the order of each component's first voxel (so the same on every run).
std::vector<std::uint32_t> connectedComponents26(const std::vector<std::uint64_t>& codes);

}  // namespace volchange::detail
