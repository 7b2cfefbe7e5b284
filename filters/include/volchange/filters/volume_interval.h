#pragma once
/// \file
/// A volume with its 95% interval, kept as the parts it was propagated from so that the volumes of
/// several intervals of a series add up with their uncertainty (VolumeInterval::sum). How the parts are
/// measured is VolumeFromChangedVoxels's business (see its header); this is only how they combine.
///
/// \code
///   const volchange::VolumeInterval& removed = summary.removed_interval;
///   std::printf("%.1f m3, 95%% in [%.1f, %.1f]\n", removed.volume_m3, removed.lo95(), removed.hi95());
///   const auto total = volchange::VolumeInterval::sum({first.removed_interval, second.removed_interval});
/// \endcode

#include <vector>

namespace volchange {

struct VolumeInterval {
  /// The two-sided 95% quantile of the normal distribution.
  static constexpr double kZ95 = 1.959963984540054;

  /// The estimate (the volume the stage reports, >= 0).
  double volume_m3 = 0.0;
  /// The volume of the cells whose change exceeds their level of detection (|dh| > LoD = 1.96 sigma_dh,
  /// the thresholded volume of DEM-of-difference work), less what cells of no change would put there by
  /// chance (sum over every cell of s^2 sigma_dh phi(1.96)); may be < 0. The lower end starts from it: a
  /// change within a cell's noise may be none at all, and the positive part of noise has a positive mean
  /// (a survey repeated with nothing changed gives a volume > 0 whose interval must still reach 0).
  double above_detection_m3 = 0.0;
  /// Standard deviation from the cells' independent height errors, the noise over each cell's points (in
  /// quadrature over the cells).
  double random_sigma_m3 = 0.0;
  /// Standard deviation from errors common to every cell of the pair (the registration's vertical
  /// offset over the cells' area): it does not average out, however many cells.
  double systematic_sigma_m3 = 0.0;
  /// Standard deviation from where the footprints' edges lie in the cells they cross (a cell's surface
  /// spread beyond the noise, over its points), summed whole over the cells: the rules that place an
  /// edge place every edge of a footprint alike, so these errors do not average out either.
  double edge_sigma_m3 = 0.0;
  /// Where a date holds two surfaces over one place (a canopy over ground it saw), the volume is measured
  /// from the top one; from the lower one it could be this much less, or more (both >= 0). Not noise: a
  /// choice the data cannot make, so the interval's ends move by them whole.
  double two_surface_below_m3 = 0.0, two_surface_above_m3 = 0.0;
  /// Where a date has a hole (no point within two of its spacings), a sample's height is the nearest
  /// point's, the hole's far side; on the hole's rim it could be as low or as high as any point there,
  /// and the volume this much less or more (both >= 0). Not noise either: the ends move by them whole.
  double unseen_below_m3 = 0.0, unseen_above_m3 = 0.0;
  /// The change of the cells within their level of detection that join no cell beyond it: left out of
  /// the estimate (it may be none at all: the noise's positive parts), inside the interval (>= 0).
  double undetected_m3 = 0.0;

  double sigma_m3() const;
  /// max(0, above_detection - two_surface_below - unseen_below - z95 sigma).
  double lo95() const;
  /// volume + undetected + two_surface_above + unseen_above + z95 sigma.
  double hi95() const;
  bool contains(double v) const { return v >= lo95() && v <= hi95(); }

  /// The volumes of several pairs added up (a series' cumulative volume): volumes, detection,
  /// undetected, two-surface and unseen parts add, the random parts add in quadrature, the systematic and edge parts linearly (consecutive pairs share a
  /// date and its registration, so their offsets are not independent: adding them is the safe bound).
  static VolumeInterval sum(const std::vector<VolumeInterval>& parts);
};

}  // namespace volchange
