#pragma once
// The volume step's ground grid: square cells of size s in x, y, through an origin on the finest
// changed voxels' lattice, indexed (ix, iy).

#include "floor_to_int.h"

namespace volchange::detail {

/// Cell (ix, iy) covers [x0 + ix s, x0 + (ix+1) s) x [y0 + iy s, ...).
struct GroundLattice {
  double x0 = 0, y0 = 0, s = 1;
  int ix(double x) const { return floorToInt((x - x0) / s); }
  int iy(double y) const { return floorToInt((y - y0) / s); }
};

}  // namespace volchange::detail
