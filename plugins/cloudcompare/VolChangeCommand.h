#pragma once
// -VOLCHANGE [-DEPTH n] [-COARSE_DEPTH n] [-LEAF_SIZE m] [-SUBVOXELS 1|8|64] [-THRESHOLD t]
//            [-MIN_COMPONENT n] [-SURFACE_DISTANCE m] [-PLANE_DISTANCE m] [-MAX_HOLE_SIZE m] [-GRID_SIZE m]
// on the first two loaded clouds (reference, then target), for CloudCompare's batch mode.

#include <ccCommandLineInterface.h>

class VolChangeCommand : public ccCommandLineInterface::Command {
 public:
  VolChangeCommand();
  bool process(ccCommandLineInterface& cmd) override;
};
