#pragma once
/// \file
/// Tracks: the connected components of pairwise feature matches, one per physical point.

#include <volchange/registration/image_block.h>

#include <vector>

namespace volchange::registration {

/// Joins \p block.pairs into tracks (union-find) and stores them in \p block.points, untriangulated.
/// A component holding two different features of one image is ambiguous (a repeated pattern, or two
/// wrong matches) and is dropped whole. Returns the number of tracks dropped that way.
int buildTracks(ImageBlock& block);

}  // namespace volchange::registration
