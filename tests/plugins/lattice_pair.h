#pragma once
// Two survey dates of a small site with known change, every coordinate on a 1/64 m lattice: a float holds
// it exactly in any frame CloudCompare or volchange picks (shifts are multiples of 1 m, local values stay
// under 2^17 m), so results computed in different frames can be compared exactly.
//
// Reference: ground 24 x 24 m; a 4 x 4 x 3 m block on it (demolished in the target). Target: the ground
// (seen where the block stood), a 3 x 3 x 1.5 m pile (added) where the ground is then hidden. Both: a
// stable 4 x 4 m patch 300 m east; the target lists it first, so CloudCompare's -GLOBAL_SHIFT AUTO gives the
// two dates different shifts.

#include <volchange/common/point_cloud.h>

#include <string>

namespace volchange::test {

struct LatticePair {
  PointCloud reference, target;
  static constexpr double kRemovedM3 = 4.0 * 4.0 * 3.0;
  static constexpr double kAddedM3 = 3.0 * 3.0 * 1.5;
};

LatticePair makeLatticePair();
/// makeLatticePair()'s two dates written as PLY files.
void writeLatticePair(const std::string& reference_path, const std::string& target_path);

}  // namespace volchange::test
