#include <volchange/filters/volume_interval.h>

#include <algorithm>
#include <cmath>

namespace volchange {

double VolumeInterval::sigma_m3() const { return std::hypot(random_sigma_m3, systematic_sigma_m3, edge_sigma_m3); }

double VolumeInterval::lo95() const {
  return std::max(0.0, above_detection_m3 - two_surface_below_m3 - unseen_below_m3 - kZ95 * sigma_m3());
}

double VolumeInterval::hi95() const {
  return volume_m3 + undetected_m3 + two_surface_above_m3 + unseen_above_m3 + kZ95 * sigma_m3();
}

VolumeInterval VolumeInterval::sum(const std::vector<VolumeInterval>& parts) {
  VolumeInterval total;
  double random2 = 0.0;
  for (const VolumeInterval& p : parts) {
    total.volume_m3 += p.volume_m3;
    total.above_detection_m3 += p.above_detection_m3;
    random2 += p.random_sigma_m3 * p.random_sigma_m3;
    total.systematic_sigma_m3 += p.systematic_sigma_m3;
    total.edge_sigma_m3 += p.edge_sigma_m3;
    total.two_surface_below_m3 += p.two_surface_below_m3;
    total.two_surface_above_m3 += p.two_surface_above_m3;
    total.unseen_below_m3 += p.unseen_below_m3;
    total.unseen_above_m3 += p.unseen_above_m3;
    total.undetected_m3 += p.undetected_m3;
  }
  total.random_sigma_m3 = std::sqrt(random2);
  return total;
}

}  // namespace volchange
