#pragma once
/// \file
/// Checks of each new image's pose against its date's other images, the fixed date and its GPS prior. A
/// new structure can look like an old one (a facade like its neighbour): its tie points agree with each
/// other but not with the fixed date, and an image that sees mostly it gets a pose that fits the fixed
/// date's copy of it. The adjustment then removes that image's consistent observations as outliers, so a
/// check on the observations left confirms the wrong pose. The checks therefore judge every image by all
/// the tie points it was matched to, before any rejection: the image's date-mates triangulate them
/// without it (a look-alike part lands where it now is, so they contradict a pose fitted to its old
/// place), and the fixed date alone triangulates the anchors that confirm a re-estimated pose.
///
/// \code
///   const std::vector<TiePoint> tracks = block.points;    // as matched, before the reconstruction
///   reconstructIncrementally(block, reconstruction);
///   PoseCheckResult r = checkPoses(block, tracks, PoseCheckOptions(), reconstruction);
///   if (r.re_estimated > 0) refineBlock(block, reconstruction, &summary);   // the restored observations
/// \endcode

#include <volchange/registration/image_block.h>
#include <volchange/registration/incremental_reconstruction.h>

#include <string>
#include <vector>

namespace volchange::registration {

struct PoseCheckOptions {
  /// A camera centre farther than this many sigmas from its GPS position, as it is and once the similarity
  /// from the date's centres to their GPS positions (robust, from 4 images) is applied (which forgives the
  /// fixed date's datum error, large far from its images), fails the check. The sigma is
  /// the priors' own, or the block's robust scatter about its priors when smaller (a GPS better than
  /// stated then catches smaller errors). Lower catches smaller errors but rejects good images.
  double prior_tolerance_sigmas = 5.0;
  /// The block's scatter about its priors is used only from this many images with a prior: fewer give
  /// no stable median.
  int min_images_for_scatter = 6;
  /// A set of tie points judges a pose only from this many points; fewer leave it unjudged by them.
  int min_check_observations = 12;
  /// A pose is contradicted by a set of tie points when the pose a PnP on them finds agrees with more than
  /// this many times as many of them as the pose does (agreeing: within
  /// ReconstructionOptions::final_max_error_px, which a sound pose's observations pass after the
  /// adjustment). A pose at its optimum agrees with as many as the PnP's; lower flags poses a little off,
  /// at the price of re-estimating sound ones.
  double contradiction_ratio = 2.0;

  bool IsValid(std::string* error) const;
};

/// What the checks measured on one image, with its final pose.
struct ImagePoseCheck {
  std::string name;
  int neighbour_points = 0;    ///< its tie points that its date's other images triangulate without it
  int neighbour_agreeing = 0;  ///< of those, within final_max_error_px of their measurement
  int neighbour_agreeing_other_pose = 0;  ///< ... with the pose a PnP on them finds instead
  int anchor_points = 0;       ///< its tie points that the fixed date triangulates alone
  int anchor_agreeing = 0;
  double prior_distance_m = -1.0;  ///< -1 without a prior
  std::string verdict;             ///< "kept", "re-estimated" or "not registered"
};

struct PoseCheckResult {
  int checked = 0;
  int re_estimated = 0;
  int unregistered = 0;
  double prior_sigma_m = 0.0;  ///< the block's robust scatter about its priors (0 when not estimated)
  std::vector<std::string> messages;  ///< one sentence per image acted on
  std::vector<ImagePoseCheck> images;  ///< every image checked

  /// Appends a later round's actions (the images list is replaced by the later one's).
  void merge(const PoseCheckResult& later);
};

/// Checks every registered, non-fixed image of \p block against \p tracks, the block's tie points as
/// matched (same order, before any observation was removed). An image its date-mates or its prior
/// contradict is re-estimated by PnP on the tie points that do not, when the fixed date confirms the new
/// pose through at least min_check_observations anchors and the prior accepts it: it gets that pose and
/// all its observations of \p tracks back (the caller refines the block). Otherwise it is unregistered.
/// Each acted-on image gets a note saying why.
PoseCheckResult checkPoses(ImageBlock& block, const std::vector<TiePoint>& tracks, const PoseCheckOptions& options,
                           const ReconstructionOptions& reconstruction);

}  // namespace volchange::registration
