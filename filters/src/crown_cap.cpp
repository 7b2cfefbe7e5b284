#include "crown_cap.h"

namespace volchange::detail {

// Sparse LiDAR seeds 1-3 (bench_families, h20l): precision 0.9664 / 0.9611 / 0.9821 -> 0.9695 / 0.9709 /
// 0.9832, F1 0.9538 / 0.9479 / 0.9400 -> 0.9552 / 0.9526 / 0.9406 (seed 2: crown points flagged 138 -> 68);
// every other family number for number the same. A third of the plane distance: LiDAR precision up to
// 0.9751-0.9862, but yard and earthworks F1 -0.0001; the other date's roughness alone (over a quarter):
// earthworks F1 -0.012 to -0.017 (a heap's curved flank is rough at a surface distance on both dates too:
// that is what the own date's test keeps).
bool roughOnBothDates(const PointColumns::LocalSurface& other_near, const PointColumns::LocalSurface& own_near,
                      float plane_distance) {
  const float half = 0.5f * plane_distance;
  const auto rough = [&](const PointColumns::LocalSurface& s) { return s.spread(0) > half * half; };
  return rough(other_near) && rough(own_near);
}

}  // namespace volchange::detail
