#include "depth_map.h"

#include <volchange/common/atomic_file.h>

#include <cstring>
#include <fstream>

namespace volchange::dense {
namespace {

constexpr char kMagic[8] = {'V', 'C', 'D', 'E', 'P', 'T', 'H', '1'};

template <typename T>
void put(std::ostream& out, const T& v) {
  out.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <typename T>
bool get(std::istream& in, T* v) {
  return static_cast<bool>(in.read(reinterpret_cast<char*>(v), sizeof(T)));
}
void putFloats(std::ostream& out, const std::vector<float>& v) {
  out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(float)));
}
bool getFloats(std::istream& in, std::vector<float>* v) {
  return static_cast<bool>(in.read(reinterpret_cast<char*>(v->data()), static_cast<std::streamsize>(v->size() * sizeof(float))));
}

}  // namespace

void DepthMap::resize(int w, int h) {
  width = w;
  height = h;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  depth.assign(n, 0.0f);
  normal.assign(3 * n, 0.0f);
  cost.assign(n, 2.0f);
}

std::uint64_t cacheKey(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

void writeDepthMap(const std::string& path, const DepthMap& map, std::uint64_t key) {
  writeFileAtomically(path, [&](std::ostream& out) {
    out.write(kMagic, sizeof(kMagic));
    put(out, key);
    put(out, static_cast<std::int32_t>(map.width));
    put(out, static_cast<std::int32_t>(map.height));
    putFloats(out, map.depth);
    putFloats(out, map.normal);
    putFloats(out, map.cost);
  });
}

bool readDepthMap(const std::string& path, std::uint64_t key, DepthMap* map) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  char magic[sizeof(kMagic)];
  std::uint64_t stored = 0;
  std::int32_t w = 0, h = 0;
  if (!in.read(magic, sizeof(magic)) || std::memcmp(magic, kMagic, sizeof(kMagic)) != 0) return false;
  if (!get(in, &stored) || stored != key || !get(in, &w) || !get(in, &h) || w <= 0 || h <= 0) return false;
  map->resize(w, h);
  return getFloats(in, &map->depth) && getFloats(in, &map->normal) && getFloats(in, &map->cost);
}

}  // namespace volchange::dense
