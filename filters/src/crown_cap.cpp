#include "crown_cap.h"

namespace volchange::detail {

// Sparse LiDAR seeds 1-3 (bench_families, h20l): precision 0.9664 / 0.9611 / 0.9821 -> 0.9695 / 0.9709 /
// 0.9832, F1 0.9538 / 0.9479 / 0.9400 -> 0.9552 / 0.9526 / 0.9406 (seed 2: crown points flagged 138 -> 68);
// every other family number for number the same. A third of the plane distance: LiDAR precision up to
// 0.9751-0.9862, but yard and earthworks F1 -0.0001; the other date's roughness alone (over a quarter):
// earthworks F1 -0.012 to -0.017 (a heap's curved flank is rough at a surface distance on both dates too:
// that is what the own date's test keeps).
// Not kept (h21g, seeds 1-3): the same test over two surface distances as well (either scale rough on both
// dates), for the crowns whose other date holds only the five or six points of a plane within one surface
// distance (earthworks): sparse LiDAR F1 0.9524 / 0.9487 / 0.9391 -> 0.9574 / 0.9531 / 0.9403, its controls
// 0 flagged on every seed, the earthworks controls 0.00013 / 0.00026 / 0.00011 -> 0 / 0.00016 / 0.00006, but
// a moved car's edges are as rough over two surface distances as a crown (their covariances alike): yard
// F1 0.8405 -> 0.8244 (seed 1); with p's own date rough within one surface distance too, 0.8284; with the
// two dates' planes over two surface distances within 26 degrees of each other (a crown swayed keeps its
// shape), 0.8357 (the LiDAR and earthworks gains the same).
bool roughOnBothDates(const PointColumns::LocalSurface& other_near, const PointColumns::LocalSurface& own_near,
                      float plane_distance) {
  const float half = 0.5f * plane_distance;
  const auto rough = [&](const PointColumns::LocalSurface& s) { return s.spread(0) > half * half; };
  return rough(other_near) && rough(own_near);
}

}  // namespace volchange::detail
