#include <volchange/registration/tracks.h>

#include <algorithm>
#include <map>
#include <numeric>

namespace volchange::registration {

namespace {
// Union-find whose components remember which images they hold, so that a union putting two features of
// one image in one track can be refused.
struct TrackForest {
  std::vector<int> parent;
  std::vector<std::vector<int>> images;  ///< per root: its images, sorted
  TrackForest(const std::vector<int>& image_of) : parent(image_of.size()), images(image_of.size()) {
    std::iota(parent.begin(), parent.end(), 0);
    for (std::size_t k = 0; k < image_of.size(); ++k) images[k] = {image_of[k]};
  }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  // False (nothing joined) when the two components share an image.
  bool unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return true;
    std::vector<int> joined;
    std::set_union(images[a].begin(), images[a].end(), images[b].begin(), images[b].end(), std::back_inserter(joined));
    if (joined.size() != images[a].size() + images[b].size()) return false;
    // The smaller root wins, so component ids do not depend on the order of the unions.
    if (b < a) std::swap(a, b);
    parent[b] = a;
    images[a] = std::move(joined);
    images[b].clear();
    images[b].shrink_to_fit();
    return true;
  }
};
}  // namespace

int buildTracks(ImageBlock& block) {
  std::vector<int> offset(block.images.size() + 1, 0);
  for (std::size_t i = 0; i < block.images.size(); ++i)
    offset[i + 1] = offset[i] + static_cast<int>(block.images[i].features.size());
  std::vector<int> image_of(offset.back());
  for (std::size_t i = 0; i < block.images.size(); ++i)
    std::fill(image_of.begin() + offset[i], image_of.begin() + offset[i + 1], static_cast<int>(i));
  TrackForest forest(image_of);
  std::vector<char> used(offset.back(), 0);
  // The strongest pairs first: a wrong match, more common in weak pairs, then meets tracks already
  // joined by sound ones and is refused rather than joining two physical points.
  std::vector<const VerifiedPair*> order;
  for (const auto& pair : block.pairs) order.push_back(&pair);
  std::stable_sort(order.begin(), order.end(),
                   [](const VerifiedPair* x, const VerifiedPair* y) { return x->matches.size() > y->matches.size(); });
  int refused = 0;
  for (const VerifiedPair* pair : order)
    for (const auto& [fa, fb] : pair->matches) {
      const int a = offset[pair->image_a] + fa, b = offset[pair->image_b] + fb;
      if (!forest.unite(a, b)) {
        ++refused;
        continue;
      }
      used[a] = used[b] = 1;
    }
  std::map<int, std::vector<Observation>> components;
  for (int i = 0; i < static_cast<int>(block.images.size()); ++i)
    for (int f = 0; f < static_cast<int>(block.images[i].features.size()); ++f)
      if (used[offset[i] + f]) components[forest.find(offset[i] + f)].push_back({i, f});
  block.points.clear();
  for (auto& [root, obs] : components) {
    if (obs.size() < 2) continue;
    TiePoint p;
    p.matched = obs;
    p.observations = std::move(obs);
    block.points.push_back(std::move(p));
  }
  return refused;
}

}  // namespace volchange::registration
