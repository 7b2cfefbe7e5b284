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
///
/// Never confidently wrong on repetitive sites (bay grids, parking rows, repeated windows): the coarse
/// stage runs at several feature scales and seeds, every distinct motion it finds is refined by the fine
/// fit, and the one that explains most of both dates wins. When a second, different motion explains
/// nearly as much (a shift by one bay), compute() throws AmbiguousAlignment naming both, unless a prior
/// decides (prefer_small_motion, initial, or max_offset leaving only one). The standard deviations it
/// reports are checked against fits on disjoint parts of the stable space (halves, quadrants) and a
/// delete-a-sector jackknife, and widened where those disagree more than the prediction allows.

#include <volchange/common/error.h>
#include <volchange/common/point_cloud.h>
#include <volchange/common/progress.h>
#include <volchange/registration/coarse_alignment.h>
#include <volchange/registration/robust_point_to_plane_icp.h>
#include <volchange/registration/similarity_transform.h>

#include <Eigen/Core>

#include <optional>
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
  /// Detection-and-refit rounds at most. A fit still moving by more than round_tolerance after the last is
  /// refused as not settling (a motion the stable surfaces barely hold).
  int max_rounds = 4;
  /// A round that moves every target point by less than this (m) ends the alternation.
  double round_tolerance = 2.0e-4;
  /// Refuse a scene whose reference surfaces constrain some motion this much less than the strongest
  /// (a planar site): the answer along that motion would be noise.
  double min_constraint_ratio = 5.0e-4;
  /// Global searches (coarse stage runs), each with its own seed, their feature radius alternating
  /// between coarse_options' and 1.6 times it: a larger radius tells repeated structure apart by more
  /// context, a smaller one keeps more features outside changed space. More searches find a look-alike
  /// motion more surely, at one coarse stage's time each.
  int searches = 2;
  /// Distinct motions refined by the fine fit and compared, at most (the searches' best by overlap).
  int hypotheses = 8;
  /// Refuse as ambiguous when the runner-up, a different motion, explains at least this share of what
  /// the best explains (RobustPointToPlaneIcp::Summary::agreement). Higher accepts more repetitive
  /// sites and risks more a wrong one; a site shifted by one of its repetitions scores 0.6-0.9.
  double ambiguity_ratio = 0.9;
  /// Between two motions that explain the scene about equally, take the smaller (the one moving the
  /// target's centre less, measured from `initial` when given) instead of refusing.
  bool prefer_small_motion = false;
  /// A prior: target -> reference on global (file) coordinates (a previous transform.json, a survey's
  /// georeference). Searched from as a hypothesis too, and between ambiguous motions the one nearer
  /// to it is taken.
  std::optional<SimilarityTransform> initial;
  /// Check the precision on disjoint parts of the stable space (two halves each way, four quadrants):
  /// each part fitted alone, its departure from the whole's fit compared with what both predictions
  /// allow; and by a delete-a-sector jackknife: the whole refitted with each of eight sectors about its
  /// centre left out, the spread of those fits a variance that needs no model of how the residuals
  /// correlate (widened to Student's t for its seven degrees of freedom). A standard deviation is widened
  /// to the larger of the two. And by the change mask's own uncertainty: the whole refitted with the
  /// changed space grown by one detector cell; how far that moves it, beyond what the samples it leaves
  /// out explain, is added in quadrature (every part shares the mask, so a changed surface leaking past
  /// its edge biases them alike and they cannot see it). Costs seventeen short fits. Off, the standard deviations are the clustered
  /// covariance's alone, which on the generated repetitive sites covered the error (3 sd, every motion)
  /// on 59% of them.
  bool check_precision = true;
  /// Refuse when the parts disagree by more than this many times what their predictions allow: the
  /// fit's model (a rigid motion on stable surfaces) does not hold.
  double max_precision_inflation = 30.0;
  /// The fine fit's samples per date may be raised up to this many where the data says its rotation is
  /// the weak link: when the rotation's predicted standard deviation, carried to the stable space's extent
  /// (the target's half-extent about each axis), exceeds the translation's, the settled fit is refitted
  /// on (that ratio)^2 times fine_options.target_points samples, at most this many, so that the rotation
  /// leaves at the site's edge about what the translation leaves everywhere. The precision check runs at
  /// the base count; what it finds beyond the base fit's prediction is a floor in degrees and metres that
  /// more samples do not shrink, added in quadrature to the denser fit's prediction. Costs one refit at
  /// the larger count on the sites that need it; at most fine_options.target_points (0): never. At 160000
  /// (the default), measured: held-out repetitive site 1020 0.0105 -> 0.0057 deg (within the issue's
  /// 0.01), tuning sites' median rotation error 0.0029 -> 0.0023 deg at +0.6 to +3.8 s CPU a site; the
  /// rule fires on the 500k demolition pair too (lever 2.6-2.8): idle on 2 cores 14.7-15.9 -> 17.7-18.7 s
  /// wall, 23.8-26.2 -> 28.8-31.0 s CPU, errors 2.1-2.5 -> 0.5-1.1 mm.
  std::size_t max_fine_samples = 160000;
  CoarseAlignment::Options coarse_options;
  RobustPointToPlaneIcp::Options fine_options;
  /// Worker threads of every stage (coarse_options' and fine_options' own are overridden), 0 = all cores.
  /// The result is the same bits whatever the number: every parallel loop writes only its own elements
  /// and every sum is taken in index order.
  int threads = 0;
  ProgressCallback progress;

  bool IsValid(std::string* error) const;
};

/// A motion the alignment considered: target -> reference on global coordinates, and how much of both
/// dates it explains (RobustPointToPlaneIcp::Summary::agreement after its fine fit).
struct AlignmentCandidate {
  SimilarityTransform global;
  double agreement = 0.0;
  /// "translation (x, y, z) m, rotation (roll, pitch, yaw) deg, explains 61.2%", about \p centre.
  std::string describe(const Eigen::Vector3d& centre) const;
};

/// Thrown by ChangeRobustAlignment::compute() when two different motions explain the stable space
/// nearly equally; what() names both and what would decide. candidates(): best first.
class AmbiguousAlignment : public Error {
 public:
  AmbiguousAlignment(const std::string& message, std::vector<AlignmentCandidate> candidates)
      : Error(message), candidates_(std::move(candidates)) {}
  const std::vector<AlignmentCandidate>& candidates() const { return candidates_; }

 private:
  std::vector<AlignmentCandidate> candidates_;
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
  /// Standard deviations of (roll, pitch, yaw) in degrees and (x, y, z) in m of the transform about
  /// deviation_centre: the last fit's clustered covariance (RobustPointToPlaneIcp::Summary::covariance),
  /// widened by precision_inflation where fits on disjoint parts, or the jackknife, disagree more than
  /// it allows (after a denser refit, fine_samples: the denser fit's covariance plus what the check at
  /// the base count found beyond the base fit's, in quadrature).
  Eigen::Matrix<double, 6, 1> standard_deviation = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Vector3d deviation_centre = Eigen::Vector3d::Zero();  ///< relative to origin (reference frame)
  /// Per motion: how many times the parts' spread, or the jackknife's, exceeds the prediction (at
  /// least 1), with precision_mask added in quadrature.
  Eigen::Matrix<double, 6, 1> precision_inflation = Eigen::Matrix<double, 6, 1>::Ones();
  /// Per motion: how far the fit moves when the changed space is grown by one detector cell, beyond
  /// the noise of the samples that leaves out, in predicted standard deviations (0: no mask).
  Eigen::Matrix<double, 6, 1> precision_mask = Eigen::Matrix<double, 6, 1>::Zero();
  int precision_parts = 0;        ///< parts fitted for the check (0: not checked)
  int precision_sectors = 0;      ///< sectors whose leave-one-out fit settled, for the jackknife (0: none)
  /// Samples per date of the fit the transform comes from: fine_options.target_points, or more when the
  /// rotation was the weak link (AlignmentOptions::max_fine_samples).
  std::size_t fine_samples = 0;
  /// The rotation's predicted standard deviation carried to the stable space's extent, over the
  /// translation's, at fine_options.target_points (what decides a denser refit).
  double rotation_lever = 0.0;
  /// The distinct motions refined and compared, best agreement first; the chosen one among them.
  std::vector<AlignmentCandidate> candidates;
  /// What chose the result: "agreement" (no other motion came close), "prefer-small-motion", "initial".
  std::string decided_by;
  CoarseAlignment::Summary coarse;   ///< the search that found the chosen motion (or the first)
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
  /// not overlap, a degenerate scene (planar; or stable surfaces that leave a motion so weakly held
  /// that a refinement round's fit still moves at its iteration limit, or that too few of its parts and
  /// leave-one-sector-out fits settle for the precision to be checked), and parts of the stable space
  /// that disagree beyond max_precision_inflation; AmbiguousAlignment when two motions explain the
  /// scene nearly equally. The message says which. Never returns a transform it could not verify.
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
