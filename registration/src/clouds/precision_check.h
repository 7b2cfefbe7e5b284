#pragma once
// Are the fine fit's predicted standard deviations honest? Each disjoint part of the stable space (two
// halves each way, four quadrants) is fitted alone from the whole's transform; its departure from the
// whole's fit, against what both predictions allow for it, says by how much the prediction is short.
// And the whole is refitted with each of eight sectors about its centre left out (a delete-a-group
// jackknife): the spread of those fits is a variance that needs no model of how residuals correlate.

#include <volchange/registration/robust_point_to_plane_icp.h>

#include <Eigen/Core>

namespace volchange::registration::detail {

struct PrecisionCheck {
  /// Fewer parts (or sectors) that settle cannot say how far the prediction is off.
  static constexpr int kMinSettled = 3;
  /// Per motion (roll, pitch, yaw, x, y, z): the larger of the RMS of the parts' departures in units of
  /// their predicted standard deviation and `jackknife`, at least 1.
  Eigen::Matrix<double, 6, 1> inflation = Eigen::Matrix<double, 6, 1>::Ones();
  int parts = 0;  ///< parts that could be fitted (a part without enough stable surface is skipped)
  /// The delete-a-sector jackknife's standard deviation in units of the whole's predicted one, widened
  /// to Student's t for its few degrees of freedom (0: fewer than three sectors' fits settled).
  Eigen::Matrix<double, 6, 1> jackknife = Eigen::Matrix<double, 6, 1>::Zero();
  int sectors = 0;  ///< sectors whose leave-one-out fit settled
  /// How far the whole's fit moves when the changed space is grown by its own resolution, beyond what
  /// the samples left out explain, in units of the whole's predicted standard deviation (0: no change
  /// mask, or the grown fit did not settle). Every part shares the mask, so a changed surface that leaks
  /// past its edge biases them alike, and neither the parts nor the jackknife see it.
  Eigen::Matrix<double, 6, 1> mask = Eigen::Matrix<double, 6, 1>::Zero();
  /// Neither the parts nor the leave-one-sector-out fits settled often enough to check the prediction:
  /// the motion hangs on a few places of the stable space (leaving out any eighth of it, the fit slides).
  bool unchecked() const { return parts < kMinSettled && sectors < kMinSettled; }
};

/// \p fine: reference and target set (its options are restored on return); \p whole: its fit on the stable space (\p stable_exclusion true
/// for changed space; \p grown_exclusion: the changed space grown by the change detector's resolution,
/// empty when there is no mask). Covariances are compared at whole.summary.covariance_centre.
/// inflation: the larger of the parts' disagreement and the jackknife (at least 1), with `mask` added
/// in quadrature.
PrecisionCheck checkPrecision(RobustPointToPlaneIcp& fine, const RobustPointToPlaneIcp::Result& whole,
                              const RobustPointToPlaneIcp::Exclusion& stable_exclusion,
                              const RobustPointToPlaneIcp::Exclusion& grown_exclusion);

/// \p covariance (rotation, translation) about \p from, expressed about \p to.
Eigen::Matrix<double, 6, 6> covarianceAbout(const Eigen::Matrix<double, 6, 6>& covariance, const Eigen::Vector3d& from,
                                            const Eigen::Vector3d& to);

}  // namespace volchange::registration::detail
