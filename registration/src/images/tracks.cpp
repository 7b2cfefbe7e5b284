#include <volchange/registration/tracks.h>

#include <algorithm>
#include <map>
#include <numeric>

namespace volchange::registration {

namespace {
struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  // The smaller root wins, so component ids do not depend on the order of the unions.
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};
}  // namespace

int buildTracks(ImageBlock& block) {
  std::vector<int> offset(block.images.size() + 1, 0);
  for (std::size_t i = 0; i < block.images.size(); ++i)
    offset[i + 1] = offset[i] + static_cast<int>(block.images[i].features.size());
  UnionFind uf(offset.back());
  std::vector<char> used(offset.back(), 0);
  for (const auto& pair : block.pairs)
    for (const auto& [fa, fb] : pair.matches) {
      const int a = offset[pair.image_a] + fa, b = offset[pair.image_b] + fb;
      used[a] = used[b] = 1;
      uf.unite(a, b);
    }
  std::map<int, std::vector<Observation>> components;
  for (int i = 0; i < static_cast<int>(block.images.size()); ++i)
    for (int f = 0; f < static_cast<int>(block.images[i].features.size()); ++f)
      if (used[offset[i] + f]) components[uf.find(offset[i] + f)].push_back({i, f});
  block.points.clear();
  int dropped = 0;
  for (auto& [root, obs] : components) {
    bool conflict = false;
    for (std::size_t k = 1; k < obs.size(); ++k) conflict |= obs[k].image == obs[k - 1].image;
    if (conflict) {
      ++dropped;
      continue;
    }
    TiePoint p;
    p.observations = std::move(obs);
    block.points.push_back(std::move(p));
  }
  return dropped;
}

}  // namespace volchange::registration
