#pragma once
/// \file
/// Descriptor matching (nearest neighbour, Lowe's ratio test, mutual check) and geometric verification of
/// a pair by a fundamental matrix estimated with OpenCV's USAC/MAGSAC.
///
/// \code
///   volchange::registration::MatchingOptions opt;
///   FeatureMatches m = verifyMatches(a, b, matchDescriptors(a, b, opt), opt);
///   // many pairs: one index per image, searched by every pair it is in
///   DescriptorIndex ia(a, opt.kd_trees), ib(b, opt.kd_trees);
///   FeatureMatches m2 = matchDescriptors(a, ia, b, ib, opt);
/// \endcode

#include <volchange/registration/descriptor_index.h>
#include <volchange/registration/image_features.h>

#include <string>
#include <utility>
#include <vector>

namespace volchange::registration {

enum class DescriptorMatcher {
  Exact,        ///< every descriptor against every other
  Approximate,  ///< randomised kd-trees (DescriptorIndex)
};

struct MatchingOptions {
  /// Exact costs n_a x n_b x 128 multiply-adds per pair (0.48 s of one core at 8000 features on both sides,
  /// a matrix product). Approximate searches kd-trees built once per image (0.13 s at 8000): 0.27 s per
  /// pair with 32 checks, for 97% of the verified matches of the exact search on a Strecha fountain pair
  /// (99% on the synthetic block), and its time grows as n log n rather than n^2. Both are deterministic.
  DescriptorMatcher matcher = DescriptorMatcher::Approximate;
  /// Randomised kd-trees per image (approximate matcher): more find the true nearest neighbour more
  /// often, at a build time and memory linear in the number.
  int kd_trees = 4;
  /// Leaves visited per query (approximate matcher), the search time linear in it: 64 finds 99% of the
  /// exact search's verified matches but costs as much as the exact search at 8000 features, 32 finds 97%.
  int kd_checks = 32;
  /// Lowe's ratio between the best and second-best descriptor distance. Lower rejects more ambiguous
  /// matches (repeated facades) but also more true ones.
  double ratio = 0.8;
  /// Keep a match only when it is also the best the other way. Costs a second search per pair with the
  /// approximate matcher, nothing extra with the exact one.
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

/// The ratio-tested (and mutual) nearest neighbours of a's descriptors in b's, by options.matcher
/// (the approximate one builds both indices for this pair only).
FeatureMatches matchDescriptors(const ImageFeatures& a, const ImageFeatures& b, const MatchingOptions& options);

/// The same with the images' indices built beforehand (options.matcher is not consulted).
FeatureMatches matchDescriptors(const ImageFeatures& a, const DescriptorIndex& index_a, const ImageFeatures& b,
                                const DescriptorIndex& index_b, const MatchingOptions& options);

/// The matches consistent with one fundamental matrix; empty when fewer than min_inliers remain.
FeatureMatches verifyMatches(const ImageFeatures& a, const ImageFeatures& b, const FeatureMatches& matches,
                             const MatchingOptions& options);

}  // namespace volchange::registration
