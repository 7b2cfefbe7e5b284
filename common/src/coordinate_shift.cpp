#include <volchange/common/coordinate_shift.h>

#include <volchange/common/error.h>

#include <cmath>
#include <sstream>

namespace volchange {

ShiftPolicy ShiftPolicy::parse(const std::string& text) {
  if (text == "auto") return automatic();
  if (text == "none") return none();
  std::istringstream in(text);
  Eigen::Vector3d v;
  char c1 = 0, c2 = 0;
  if (in >> v.x() >> c1 >> v.y() >> c2 >> v.z() && c1 == ',' && c2 == ',' && (in >> std::ws).eof() &&
      v.allFinite())
    return fixed(v);
  throw Error("shift '" + text + "': expected auto, none or X,Y,Z (three numbers separated by commas)");
}

Eigen::Vector3d ShiftPolicy::shiftFor(const Eigen::Vector3d& first_point) const {
  switch (mode) {
    case Mode::None: return Eigen::Vector3d::Zero();
    case Mode::Explicit: return value;
    case Mode::Auto: break;
  }
  if (!first_point.allFinite() || first_point.cwiseAbs().maxCoeff() <= kAutoShiftThreshold)
    return Eigen::Vector3d::Zero();
  Eigen::Vector3d s;
  for (int k = 0; k < 3; ++k) s[k] = std::round(first_point[k] / kAutoShiftStep) * kAutoShiftStep;
  return s;
}

}  // namespace volchange
