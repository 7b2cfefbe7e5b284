#pragma once
/// \file
/// Cloud-only registration of one survey date onto another when a large part of the scene has really
/// changed: a coarse global alignment (coarse_alignment.h) for dates metres and degrees apart, then
/// rounds of "mark changed space with the change detector, refit robustly on what is left"
/// (robust_point_to_plane_icp.h) until the transform stops moving.
///
/// \code
///   volchange::registration::ChangeRobustAlignment align;
///   align.options().max_offset = 20.0;                 // dates georeferenced by consumer GPS
///   align.setReferenceCloud(date1);                    // kept by reference until compute()
///   align.setTargetCloud(date2);
///   const volchange::registration::AlignmentResult r = align.compute();
///   std::cout << r.FullReport();
///   volchange::PointCloud date2_aligned = volchange::registration::applyAlignment(date2, r);
/// \endcode
/// or, in one call, `alignToReference(date1, date2, options)`.

#include <volchange/common/point_cloud.h>
#include <volchange/common/progress.h>
#include <volchange/registration/coarse_alignment.h>
#include <volchange/registration/robust_point_to_plane_icp.h>
#include <volchange/registration/similarity_transform.h>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace volchange::registration {

struct AlignmentOptions {
  TransformModel model = TransformModel::Rigid;
  /// Largest displacement expected between the dates (m); 0 = unbounded. See CoarseAlignment::Options.
  double max_offset = 0.0;
  /// Run the global stage. Off only when the dates are known to be within a few working voxels (then
  /// the fine stage alone is faster and cannot be fooled by look-alike structures).
  bool coarse = true;
  /// Alternate with the change detector. Off leaves only the robust loss to ignore change, which holds
  /// while changed surfaces are a minority of the points near a stable plane.
  bool detect_change = true;
  /// Edge of the change detector's finest voxel (m) while aligning; 0 = 8 median point spacings of the
  /// reference. Coarse on purpose: the question is which space to leave out, not the volume.
  double change_cell = 0.0;
  /// Space within this distance (m) of a point the detector found changed (its point-level verdicts, of
  /// either date) is left out of the fit; 0 = 2 median spacings of the points it ran on, so that a sample
  /// between two changed points is caught. Why not the changed cells, grown by a margin: on a mostly
  /// changed site that margin drops much of the stable surface beside the changes (the walls and ground
  /// next to a demolished part), and that surface is what pins the rotation (40%-changed crop of the
  /// demolition series from 15 m / 5 deg, seeds 1-3: 0.010-0.012 deg of error with a one-cell margin,
  /// 0.002-0.007 with these verdicts). What the margin also kept out, the detector's misses within a few
  /// noise levels of the other date (swaying crowns, rubble), the fine fit leaves out by their own
  /// roughness (RobustPointToPlaneIcp::Options::plane_candidates). Larger = the unflagged rim of a change
  /// kept out too, at the cost of the stable surface beside it.
  double change_reach = 0.0;
  /// Detection-and-refit rounds at most.
  int max_rounds = 4;
  /// A round that moves every target point by less than this (m) ends the alternation.
  double round_tolerance = 2.0e-4;
  /// Refuse a scene whose reference surfaces constrain some motion this much less than the strongest
  /// (a planar site): the answer along that motion would be noise.
  double min_constraint_ratio = 5.0e-4;
  CoarseAlignment::Options coarse_options;
  RobustPointToPlaneIcp::Options fine_options;
  ProgressCallback progress;

  bool IsValid(std::string* error) const;
};

struct AlignmentResult {
  /// Target -> reference for coordinates relative to \p origin (the reference's shift):
  /// reference_global - origin = transform(target_global - origin). Translation in metres, readable.
  SimilarityTransform transform;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  TransformModel model = TransformModel::Rigid;

  double rms = 0.0;              ///< point-to-plane RMS on the stable samples used by the last fit, m
  double sigma = 0.0;            ///< robust residual scale of the last fit, m
  double fraction_used = 0.0;    ///< of the target samples, the share with weight in the last fit
  double changed_fraction = 0.0; ///< of the target samples, the share in changed space (last round)
  int rounds = 0;                ///< detection-and-refit rounds
  int fine_iterations = 0;       ///< ICP iterations over all rounds
  bool converged = false;        ///< the last round moved the target by less than round_tolerance
  CoarseAlignment::Summary coarse;
  std::vector<RobustPointToPlaneIcp::Summary> fine;  ///< one per round
  double seconds = 0.0;

  /// The same map on global (file) coordinates: reference_global = global()(target_global).
  SimilarityTransform global() const { return transform.rebased(-origin, -origin); }
  std::string BriefReport() const;
  std::string FullReport() const;
};

class ChangeRobustAlignment {
 public:
  AlignmentOptions& options() { return options_; }
  void setOptions(const AlignmentOptions& options) { options_ = options; }
  /// Kept by reference until compute().
  void setReferenceCloud(const PointCloud& reference) { reference_ = &reference; }
  void setTargetCloud(const PointCloud& target) { target_ = &target; }

  /// Throws volchange::Error on invalid options, empty or tiny clouds, non-finite points, clouds that do
  /// not overlap, and a degenerate scene (planar; or stable surfaces that leave a motion so weakly held
  /// that a refinement round's fit still moves at its iteration limit); the message says which. Never
  /// returns a transform it could not verify.
  AlignmentResult compute() const;

 private:
  AlignmentOptions options_;
  const PointCloud* reference_ = nullptr;
  const PointCloud* target_ = nullptr;
};

/// ChangeRobustAlignment in one call (what `volchange series --align` uses for every date).
AlignmentResult alignToReference(const PointCloud& reference, const PointCloud& target,
                                 const AlignmentOptions& options = {});

/// The target with every point moved by \p alignment (in double) and held relative to
/// alignment.origin (the reference's shift); all fields kept, normals (nx ny nz) rotated.
PointCloud applyAlignment(const PointCloud& target, const AlignmentResult& alignment);

/// The same for any similarity given on global coordinates, expressed in \p new_shift.
PointCloud applyTransform(const PointCloud& cloud, const SimilarityTransform& global, const Eigen::Vector3d& new_shift);

}  // namespace volchange::registration
