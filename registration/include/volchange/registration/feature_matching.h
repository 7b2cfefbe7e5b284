#pragma once
/// \file
/// Descriptor matching (nearest neighbour, Lowe's ratio test, mutual check) and geometric verification of
/// a pair by a fundamental matrix estimated with OpenCV's USAC/MAGSAC.
///
/// \code
///   volchange::registration::MatchingOptions opt;
///   FeatureMatches m = verifyMatches(a, b, matchDescriptors(a, b, opt), opt);
/// \endcode

#include <volchange/registration/image_features.h>

#include <string>
#include <utility>
#include <vector>

namespace volchange::registration {

struct MatchingOptions {
  /// Lowe's ratio between the best and second-best descriptor distance. Lower rejects more ambiguous
  /// matches (repeated facades) but also more true ones.
  double ratio = 0.8;
  /// Keep a match only when it is also the best the other way. Costs nothing extra here.
  bool mutual_check = true;
  /// MAGSAC's maximum residual in working pixels. Looser keeps more matches on a distorted lens before
  /// self-calibration; tighter lets fewer wrong matches through.
  double verification_threshold_px = 3.0;
  /// A pair with fewer verified matches is dropped: below ~15 a fundamental matrix is not trustworthy.
  int min_inliers = 15;

  bool IsValid(std::string* error) const;
};

/// (feature index in a, feature index in b).
using FeatureMatches = std::vector<std::pair<int, int>>;

/// Exhaustive nearest neighbours on the descriptors (exact, so the result is deterministic).
FeatureMatches matchDescriptors(const ImageFeatures& a, const ImageFeatures& b, const MatchingOptions& options);

/// The matches consistent with one fundamental matrix; empty when fewer than min_inliers remain.
FeatureMatches verifyMatches(const ImageFeatures& a, const ImageFeatures& b, const FeatureMatches& matches,
                             const MatchingOptions& options);

}  // namespace volchange::registration
