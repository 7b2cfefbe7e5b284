#include <volchange/registration/tracks.h>

#include <numeric>

namespace volchange::registration {

namespace {
const std::vector<Observation>& trackOf(const TiePoint& p) { return p.matched.empty() ? p.observations : p.matched; }

int registeredObservations(const ImageBlock& block, const TiePoint& p) {
  int n = 0;
  for (const auto& o : p.observations) n += block.images[o.image].registered ? 1 : 0;
  return n;
}

// Whether one point explains both tie points' observations in registered images.
bool explainsBoth(const ImageBlock& block, const TiePoint& a, const TiePoint& b, const Eigen::Vector3d& X,
                  double max_error_px) {
  for (const TiePoint* p : {&a, &b})
    for (const auto& o : p->observations)
      if (block.images[o.image].registered && !(block.reprojectionError(o, X) <= max_error_px)) return false;
  return true;
}
}  // namespace

int mergeTracks(ImageBlock& block, double max_error_px) {
  std::vector<int> offset(block.images.size() + 1, 0);
  for (std::size_t i = 0; i < block.images.size(); ++i)
    offset[i + 1] = offset[i] + static_cast<int>(block.images[i].features.size());
  std::vector<int> track_of(offset.back(), -1);
  for (int t = 0; t < static_cast<int>(block.points.size()); ++t)
    for (const auto& o : trackOf(block.points[t])) track_of[offset[o.image] + o.feature] = t;
  // Tracks merged into another point to the one that holds them now.
  std::vector<int> into(block.points.size());
  std::iota(into.begin(), into.end(), 0);
  auto find = [&](int t) {
    while (into[t] != t) t = into[t] = into[into[t]];
    return t;
  };
  int merged = 0;
  for (const auto& pair : block.pairs)
    for (const auto& [fa, fb] : pair.matches) {
      int ta = track_of[offset[pair.image_a] + fa], tb = track_of[offset[pair.image_b] + fb];
      if (ta < 0 || tb < 0) continue;
      ta = find(ta);
      tb = find(tb);
      if (ta == tb) continue;
      TiePoint& a = block.points[ta];
      TiePoint& b = block.points[tb];
      if (!a.triangulated || !b.triangulated) continue;
      const int na = registeredObservations(block, a), nb = registeredObservations(block, b);
      const Eigen::Vector3d X = (na * a.position + nb * b.position) / std::max(1, na + nb);
      if (!explainsBoth(block, a, b, X, max_error_px)) continue;
      // The lower index keeps the point, so the result does not depend on which match found the link.
      if (tb < ta) std::swap(ta, tb);
      TiePoint& keep = block.points[ta];
      TiePoint& gone = block.points[tb];
      std::vector<Observation> track = trackOf(keep);
      const std::vector<Observation>& more = trackOf(gone);
      track.insert(track.end(), more.begin(), more.end());
      keep.observations.insert(keep.observations.end(), gone.observations.begin(), gone.observations.end());
      keep.matched = std::move(track);
      keep.position = X;
      // Emptied, not erased: callers index block.points alongside copies of the tracks.
      gone = TiePoint();
      into[tb] = ta;
      ++merged;
    }
  return merged;
}

}  // namespace volchange::registration
