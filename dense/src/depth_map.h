#pragma once
// A per-image depth and normal map, and its cache on disk keyed by everything it depends on.

#include <cstdint>
#include <string>
#include <vector>

namespace volchange::dense {

/// z-depth (0: none), unit normal in the camera frame (facing the camera) and photometric cost per pixel.
struct DepthMap {
  int width = 0;
  int height = 0;
  std::vector<float> depth;
  std::vector<float> normal;  ///< 3 per pixel
  std::vector<float> cost;

  void resize(int w, int h);
  float at(int x, int y) const { return depth[static_cast<std::size_t>(y) * width + x]; }
};

/// 64-bit FNV-1a of \p text: the cache key of a depth map from the description of its inputs.
std::uint64_t cacheKey(const std::string& text);

/// Writes \p map with \p key atomically to \p path.
void writeDepthMap(const std::string& path, const DepthMap& map, std::uint64_t key);
/// Reads \p path into \p map when it exists, is complete and was written with \p key; false otherwise
/// (a stale or foreign file is not an error: it is recomputed and overwritten).
bool readDepthMap(const std::string& path, std::uint64_t key, DepthMap* map);

}  // namespace volchange::dense
