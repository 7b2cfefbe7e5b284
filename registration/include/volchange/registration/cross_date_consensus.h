#pragma once
/// \file
/// Which motion the new date's block follows among those its cross-date tie points support. Change
/// that looks like the old site (a facade rebuilt beside its old place, material moved with its texture)
/// ties the dates through a second consistent set of tie points, a rigid motion away from the stable
/// site; a block that follows it bends as a whole, and each image then agrees with its date-mates, so no
/// check of one image sees it. Here every cross-date track as matched (before any rejection) is placed
/// twice, by the fixed date alone and by the new date alone; the consistent sets are found by sequential
/// RANSAC of a similarity between the two, and the set covering the larger part of the site in plan is
/// taken as the stable one: change is local, the site is not.
///
/// \code
///   CrossDateConsensus c = crossDateConsensus(block, tracks, reconstruction.triangulation);
///   if (!c.follows_stable_set) std::cerr << c.message << "\n";
/// \endcode

#include <volchange/registration/image_block.h>
#include <volchange/registration/similarity_datum.h>
#include <volchange/registration/triangulation.h>

#include <string>
#include <vector>

namespace volchange::registration {

struct CrossDateConsensusOptions {
  /// A track belongs to a set when the set's motion takes its fixed-date position to within this many
  /// pixel footprints (the median over the tracks of a pixel at the track's depth in the new date) of its
  /// new-date position. Lower separates smaller look-alike motions but splits the stable site where its
  /// points are placed poorly (far, narrow angles).
  double threshold_pixels = 5.0;
  /// A second set counts from this many tracks (fewer are mismatches).
  int min_set_points = 30;
  /// The block follows a set when this fraction of its tracks is within the threshold without any motion.
  double min_followed_fraction = 0.5;

  bool IsValid(std::string* error) const;
};

struct ConsistentTrackSet {
  int tracks = 0;
  Similarity motion;             ///< fixed-date positions to new-date positions
  double footprint_m2 = 0.0;     ///< area of its tracks' convex hull in plan (x, y)
  double followed_fraction = 0.0;
};

struct CrossDateConsensus {
  int cross_date_tracks = 0;     ///< tracks the fixed date and the new date both place
  double threshold_m = 0.0;
  std::vector<ConsistentTrackSet> sets;  ///< as found, largest first (at most two)
  int stable_set = -1;           ///< index into sets; -1 when none was found
  std::vector<int> track_set;    ///< per track: index into sets, -1 in none
  bool follows_stable_set = true;
  std::string message;           ///< one sentence: what was found

  std::string BriefReport() const { return message; }
};

/// Judges the registered, non-fixed images of \p block against the fixed ones through \p tracks (the
/// block's tie points as matched, before any observation was removed).
CrossDateConsensus crossDateConsensus(const ImageBlock& block, const std::vector<TiePoint>& tracks,
                                      const TriangulationOptions& triangulation,
                                      const CrossDateConsensusOptions& options = CrossDateConsensusOptions());

}  // namespace volchange::registration
