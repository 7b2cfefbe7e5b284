#pragma once
/// \file
/// The datum of a free network: the similarity (scale, rotation, translation) taking the reconstructed
/// camera centres to their GPS positions, estimated robustly so that a GPS outlier cannot tilt the block.
///
/// \code
///   auto fit = volchange::registration::estimateRobustSimilarity(free_centres, gps_centres, 3 * sigma);
///   if (fit.valid) volchange::registration::applySimilarity(fit.transform, &block);
/// \endcode

#include <volchange/registration/image_block.h>

#include <Eigen/Core>

#include <vector>

namespace volchange::registration {

/// x' = scale * rotation * x + translation.
struct Similarity {
  double scale = 1.0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Vector3d apply(const Eigen::Vector3d& x) const { return scale * rotation * x + translation; }
};

/// Least squares (Umeyama 1991); with equal weights the centroid of \p from maps onto that of \p to.
Similarity estimateSimilarity(const std::vector<Eigen::Vector3d>& from, const std::vector<Eigen::Vector3d>& to);

struct RobustSimilarity {
  Similarity transform;
  std::vector<char> inliers;  ///< per correspondence
  int inlier_count = 0;
  double inlier_rmse = 0.0;   ///< metres, after the final least-squares fit on the inliers
  bool valid = false;         ///< at least three non-collinear inliers
};

/// Consensus over 3-point samples (every triple when there are few, a fixed-seed draw otherwise), then
/// least squares on the largest consensus set, repeated until the set stops changing. \p threshold_m is
/// the largest residual of an inlier (about three GPS sigmas).
RobustSimilarity estimateRobustSimilarity(const std::vector<Eigen::Vector3d>& from,
                                          const std::vector<Eigen::Vector3d>& to, double threshold_m);

/// How well positions each known to \p sigma_m fix a similarity's rotation: the 1-sigma angle in degrees
/// about the axis they fix worst, sigma over the root of the summed squared distances from that axis
/// (through their centroid, along their longest spread). Camera centres on one flight line leave the
/// block's roll about the line to this: 4 centres 0.25 m off a line with 3 cm noise, 3.3 degrees (with
/// 0.3 m, 34 by this linear estimate, about 41 in fact).
double weakestRotationSigmaDegrees(const std::vector<Eigen::Vector3d>& positions, double sigma_m);

/// Moves every registered pose and triangulated point of \p block by \p s.
void applySimilarity(const Similarity& s, ImageBlock* block);

}  // namespace volchange::registration
