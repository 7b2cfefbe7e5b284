#pragma once
/// \file
/// Tracks: the connected components of pairwise feature matches, one per physical point.

#include <volchange/registration/image_block.h>

#include <vector>

namespace volchange::registration {

/// Joins \p block.pairs into tracks (union-find, the pairs with most matches first) and stores them in
/// \p block.points, untriangulated. A match that would put two features of one image in one track (a
/// repeated pattern, or a wrong match) is refused, and the track keeps the matches of the stronger pairs:
/// dropping such a component whole loses the long tracks that tie a long walk together. Returns the
/// number of matches refused.
int buildTracks(ImageBlock& block);

/// Joins triangulated tie points that a verified match links (tracks split where buildTracks refused a
/// match, or built apart) when their average, weighted by their observations in registered images,
/// reprojects within \p max_error_px in every one of them (COLMAP's track merging): longer tracks, more
/// constraints per point. A merged track may hold two features of one image (SIFT's repeated keypoints at
/// one place). The point merged away is left empty, so block.points keeps its indices. Returns the merges.
int mergeTracks(ImageBlock& block, double max_error_px);

}  // namespace volchange::registration
