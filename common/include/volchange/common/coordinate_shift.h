#pragma once
/// \file
/// How a reader chooses the shift that keeps float coordinates precise.

#include <Eigen/Core>

#include <string>

namespace volchange {

/// Auto: a shift is applied when a coordinate's magnitude exceeds kAutoShiftThreshold; it is the first
/// valid point rounded to kAutoShiftStep metres, so that the shift is a readable round number and all
/// points of a site of a few km stay within float's sub-millimetre range.
/// None: no shift (precision falls with the magnitude; a warning is recorded when it drops under 1 mm).
/// Explicit: the given shift, e.g. the one of the first cloud of a project so that all dates share it.
struct ShiftPolicy {
  enum class Mode { Auto, None, Explicit };
  Mode mode = Mode::Auto;
  Eigen::Vector3d value = Eigen::Vector3d::Zero();

  static constexpr double kAutoShiftThreshold = 1.0e3;
  static constexpr double kAutoShiftStep = 100.0;

  static ShiftPolicy automatic() { return {}; }
  static ShiftPolicy none() { return {Mode::None, Eigen::Vector3d::Zero()}; }
  static ShiftPolicy fixed(const Eigen::Vector3d& v) { return {Mode::Explicit, v}; }

  /// Parses "auto", "none" or "X,Y,Z"; throws volchange::Error with the text on anything else.
  static ShiftPolicy parse(const std::string& text);

  /// The shift this policy gives for a cloud whose first valid point is \p first_point.
  Eigen::Vector3d shiftFor(const Eigen::Vector3d& first_point) const;
};

}  // namespace volchange
