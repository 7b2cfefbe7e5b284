#pragma once
/// \file
/// Multi-view triangulation of a tie point from registered images, with the checks that keep a weak or
/// wrong point out of the bundle adjustment.

#include <volchange/registration/image_block.h>

#include <vector>

namespace volchange::registration {

struct TriangulationOptions {
  /// The largest angle between two rays of the point must reach this: a smaller one has an ill-defined
  /// depth. Lower keeps more points far from the cameras, at the price of noisier ones.
  double min_angle_deg = 1.5;
  /// Every observation used must reproject within this (working pixels).
  double max_error_px = 4.0;
};

/// Triangulates \p point from its observations in images accepted by \p use (registered ones by default)
/// by linear least squares on the undistorted rays, then drops observations over max_error_px and
/// solves again. Returns false (point untouched) when fewer than two observations remain, a point falls
/// behind a camera, or the angle is too small. On success, point.position is set; the observations
/// are kept as they are.
bool triangulatePoint(const ImageBlock& block, const TriangulationOptions& options, TiePoint* point,
                      const std::vector<char>* use = nullptr);

/// Triangulates every untriangulated track with at least two usable observations. Returns how many.
int triangulateTracks(ImageBlock& block, const TriangulationOptions& options, const std::vector<char>* use = nullptr);

/// The largest angle between two rays of \p point's observations in registered images, degrees.
double maxTriangulationAngleDeg(const ImageBlock& block, const TiePoint& point);

/// Marks untriangulated the points whose registered observations' rays meet at less than \p min_angle_deg
/// (an adjustment can slide a point along its rays until they are nearly parallel: its depth is then
/// noise). Returns how many.
int removeNarrowPoints(ImageBlock& block, double min_angle_deg);

}  // namespace volchange::registration
