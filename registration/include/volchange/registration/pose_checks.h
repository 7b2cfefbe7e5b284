#pragma once
/// \file
/// Checks of each new image's pose against the fixed date and against its GPS prior. A new structure can
/// look like an old one (a facade like its neighbour): its tie points agree with each other but not with
/// the fixed date, and an image resting on them gets a wrong pose that the bundle adjustment keeps. Such an
/// image is re-estimated from the tie points the fixed date confirms, or reported as not registered.

#include <volchange/registration/image_block.h>
#include <volchange/registration/incremental_reconstruction.h>

#include <string>
#include <vector>

namespace volchange::registration {

struct PoseCheckOptions {
  /// A camera centre farther than this many prior sigmas from its GPS position fails the check. Lower
  /// catches smaller errors but rejects good images under a poor GPS.
  double prior_tolerance_sigmas = 5.0;
  /// The fixed date must confirm the pose through at least this many tie points it triangulates alone;
  /// an image with fewer is only checked against its prior.
  int min_anchor_observations = 12;
  /// The median reprojection error of those tie points must stay under this (working pixels).
  double max_anchor_median_px = 2.0;
};

struct PoseCheckResult {
  int checked = 0;
  int re_estimated = 0;
  int unregistered = 0;
  std::vector<std::string> messages;  ///< one sentence per image acted on
};

/// Checks every registered, non-fixed image of \p block. Images re-estimated get a new pose and a note;
/// images that cannot be are unregistered with a note saying why.
PoseCheckResult checkPoses(ImageBlock& block, const PoseCheckOptions& options,
                           const ReconstructionOptions& reconstruction);

}  // namespace volchange::registration
