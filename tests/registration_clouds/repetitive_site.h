#pragma once
// Generated sites made of repeated structure, the case where a feature-based global alignment finds a
// look-alike motion as readily as the true one: an open parking garage on a regular bay grid, rows of
// parked cars on a stall grid, a facade with repeated windows, and trees. Between the two dates part of
// the site really changes (garage bays demolished, cars come and go, a stockpile appears), 30-60 % of
// the points in all; the second date is displaced as consumer GPS leaves it. Shared by the tests and
// bench_alignment, so that the bench measures the scenes the tests check.

#include "synthetic_site.h"  // PointCloud, SimilarityTransform, displacement()

#include <functional>
#include <string>

namespace volchange::test {

struct RepetitiveSiteOptions {
  std::uint32_t seed = 1;
  double spacing = 0.35;          ///< mean sample spacing, m
  double noise = 0.015;           ///< Gaussian along the surface normal, m
  double min_changed = 0.30;      ///< the layout is redrawn until this share ...
  double max_changed = 0.60;      ///< ... to this share of both dates' points lies in changed space
  double max_offset = 15.0;       ///< largest translation of the second date, m
  double max_rotation = 5.0;      ///< largest rotation angle of the second date, degrees
  double bay = 16.0;              ///< garage bay grid, m
  /// A truly ambiguous site instead: a row of periodic_bays open bays of \p bay m, two bays deep (a
  /// 6.4 m partition wall on every bay line, a back wall), on flat ground a bay wider all round, nothing
  /// else and nothing changed, so that a shift by one bay explains all but one strip of both dates (14
  /// of 15) as well as the truth explains all of them.
  int periodic_bays = 0;
  Eigen::Vector3d origin{512000.0, 5403000.0, 120.0};
};

struct RepetitivePair {
  PointCloud reference, target;                      ///< target: the second date, displaced
  std::vector<std::uint8_t> reference_changed, target_changed;
  double changed_fraction = 0.0;                     ///< of both dates' points
  registration::SimilarityTransform truth;           ///< target global -> reference global
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< the site's centre, global
  std::string layout;                                ///< what was generated, for messages
};

/// Deterministic in options.seed.
RepetitivePair makeRepetitivePair(const RepetitiveSiteOptions& options);

/// The truly stable space of \p pair: true for a position (the reference's local frame, that is global
/// minus pair.reference.shift) within about two cells of \p cell m of a truly changed point of either
/// date (the target's carried by the truth). What a perfect change detector would leave out.
std::function<bool(const Eigen::Vector3d&)> trulyChangedSpace(const RepetitivePair& pair, double cell = 0.7);

}  // namespace volchange::test
