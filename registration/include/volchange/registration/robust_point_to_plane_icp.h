#pragma once
/// \file
/// The fine stage: point-to-plane ICP whose every step is a robust (Tukey or Huber) weighted least
/// squares, so that the points of a changed part of the scene, far from any reference plane, weigh
/// nothing, and whose correspondences can be restricted to stable space by a predicate (the change
/// detector's verdict).
///
/// \code
///   volchange::registration::RobustPointToPlaneIcp icp;
///   icp.setReference(reference_points);                // builds planes once, reused by every align()
///   auto r = icp.align(target_points, coarse.transform, [&](const Eigen::Vector3d& p) {
///     return changed_space.contains(p);               // excluded from the fit
///   });
///   std::cout << r.summary.BriefReport() << "\n";
/// \endcode

#include <volchange/common/progress.h>
#include <volchange/registration/similarity_transform.h>

#include <Eigen/Core>

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace volchange::registration {

enum class RobustLoss {
  /// Redescending: residuals beyond ~4.7 sigma weigh exactly nothing. The right loss when a large share
  /// of the scene has changed, but it needs a start within the basin (the coarse stage gives that).
  Tukey,
  /// Convex: large residuals still pull, linearly. Converges from further away, but changed space
  /// biases the answer in proportion to its share.
  Huber,
};

class RobustPointToPlaneIcp {
 public:
  struct Options {
    TransformModel model = TransformModel::Rigid;
    RobustLoss loss = RobustLoss::Tukey;
    /// Reference planes: the reference is thinned to voxel centroids so that about this many remain.
    /// Centroids average the surface noise away; more of them follow finer detail, at more memory.
    std::size_t reference_points = 250000;
    /// Target samples in the fit (and as many reference samples when symmetric). Precision grows as
    /// sqrt(count): 40k samples at 2 cm noise pin the translation to ~0.1 mm, far under what the surfaces
    /// themselves allow.
    std::size_t target_points = 40000;
    /// Voxel centroids per plane (of either date), at most: a plane grows from min_plane_neighbours,
    /// closest first, up to this many while the next centroid lies on it (plane_stop_sigmas). A plane
    /// spans about sqrt(its count) voxels; on faces narrower than that (a column, a slab's edge, a car's
    /// side, a window's reveal) a fixed count straddles the edge and its offset and normal are pulled off
    /// the face, the same way in both dates, so the misfit turns the yaw that those small faces hold;
    /// fewer centroids follow smaller faces at more plane noise. Fitted from the truth on the true stable
    /// space of the generated repetitive sites (tuning seeds 2001-2016, bench_alignment --repetitive 16
    /// 2001 --truth MAX MIN STOP), the yaw error's RMS with a fixed count was 0.0061 deg at 12 (max
    /// 0.0131), 0.0028 at 6 (max 0.0046). A fixed 6 broke the demolition series' crops (5 m around both
    /// buildings: 0.0189 deg instead of 0.0081), where large noisy faces want wider planes.
    int plane_neighbours = 12;
    /// The fewest centroids per plane; equal to plane_neighbours: a fixed count.
    int min_plane_neighbours = 6;
    /// A plane takes the next centroid while its distance from the plane stays within this many standard
    /// deviations of the cloud's plane noise (the median residual of the smallest planes, mostly inside
    /// a face) and the plane's own uncertainty there. Inside a face, however noisy, planes grow to the
    /// full count; the first centroid on another face lies voxels off and stops the plane at the edge.
    double plane_stop_sigmas = 3.0;
    /// Each sample is matched to the nearest of its this many nearest planes whose normal agrees with the
    /// sample's own surface (min_normal_agreement), from its own date's planes; 1 takes the nearest plane
    /// whatever its orientation. Near an edge or a low step (a slab's 0.3 m side under a 0.4 m voxel) the
    /// nearest plane is often the other face's: the sample then slides along it, and the sideways hold
    /// that small faces give the yaw is lost. More candidates find a face's plane further off, at the cost
    /// of a k-nearest search per sample and iteration. Above 1, a sample whose own surface is not smooth
    /// (no planar own plane: crowns, rubble, corners) is not measured at all.
    int plane_candidates = 6;
    /// Cosine of the largest angle between a sample's own normal and its plane's (0.8: 37 degrees). Far
    /// above the normals' noise, far below the angle between two faces.
    double min_normal_agreement = 0.8;
    /// Reference planes rougher than this surface variation (vegetation, edges) are not used.
    double max_surface_variation = 0.05;
    /// Weigh each correspondence by 1 / (sigma^2 + the reference plane's own variance at the point):
    /// planes fitted across an edge, a step or a curve, and points far out on a plane's tilt, pull less.
    /// Costs nothing measurable; off gives every matched plane the same trust.
    bool plane_uncertainty_weights = true;
    /// Also measure the reference's samples against the target's own planes, in the same robust solve.
    /// Each date's plane errors (noise, an edge rounded by the voxel centroids, a plane that straddles a
    /// step) then pull both ways and largely cancel, where a one-sided fit takes them all from the
    /// reference. Costs the target's planes and twice the correspondences per iteration.
    bool symmetric = true;
    /// Correspondences further apart than this at the start are ignored (m); 0 takes 3 reference voxels.
    /// The coarse stage's working voxel is a good value: its error is about one voxel.
    double initial_max_distance = 0.0;
    int max_iterations = 60;
    /// Converged when a step moves every sample by less than this (m).
    double tolerance = 1.0e-5;
    /// The robust scale never goes under this (m), so that a noise-free synthetic cloud still converges.
    double min_sigma = 1.0e-4;
    /// Refuse when the weakest motion is constrained this much less than the strongest (see
    /// ConstraintStrength): a planar or cylindrical stable scene cannot fix all six degrees of freedom.
    /// 5e-4 leaves the weakest motion ~45 times less precise than the best: a few mm on a survey of
    /// tens of thousands of samples. Measured on planes four reference voxels wide, where the normals'
    /// noise barely shows: a flat site with 1-5 cm noise at 0.1-0.5 m spacing scores 1e-6 to 5e-5, the
    /// generated building sites and the demolition scene 0.06-0.22. Only noise as large as the spacing
    /// (10 cm at 0.1 m) reaches the threshold.
    double min_constraint_ratio = 5.0e-4;
    /// Summary::agreement counts residuals under this (m, Tukey-weighted); 0 = one reference voxel.
    /// Competing motions compare only at one scale: a few times the residuals' sigma separates a
    /// motion a fraction of a voxel off from the right one, a voxel does not.
    double agreement_scale = 0.0;
    /// Worker threads, 0 = all cores. The result is the same bits whatever the number: every parallel
    /// loop writes only its own elements and every sum is taken in index order.
    int threads = 0;
    ProgressCallback progress;

    bool IsValid(std::string* error) const;
  };

  struct Summary {
    int iterations = 0;
    bool converged = false;
    std::size_t samples = 0;          ///< samples offered: the target's, and the reference's when symmetric
    std::size_t used = 0;             ///< of them, with non-zero weight in the last step
    std::size_t excluded = 0;         ///< of them, rejected by the stable-space predicate
    double sigma = 0.0;               ///< robust residual scale (1.4826 MAD), m
    double rms = 0.0;                 ///< RMS point-to-plane residual of the used samples, m
    double constraint_ratio = 0.0;    ///< see Options::min_constraint_ratio
    /// What the used surfaces leave of each motion at the residuals' scale (sigma^2 times the inverse
    /// information, on the constraint check's wide planes): roll, pitch, yaw in degrees, then x, y, z in
    /// m, about the used samples' centroid. A lower bound on the error: a bias adds to it.
    Eigen::Matrix<double, 6, 1> predicted_deviation = Eigen::Matrix<double, 6, 1>::Zero();
    /// The fit's covariance (roll, pitch, yaw in radians, then x, y, z in m) about covariance_centre
    /// (the used samples' weighted centroid, reference frame): the cluster-robust estimate, where the
    /// residuals of one neighbourhood (sharing planes, a misfit along a surface) count as one
    /// observation, never under the noise-only figure predicted_deviation gives.
    Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Vector3d covariance_centre = Eigen::Vector3d::Zero();
    /// Share of all samples offered (both dates') that lie on the other date's surface after the fit,
    /// Tukey-weighted at Options::agreement_scale whatever the fit's sigma: what the motion explains. A
    /// motion off by a look-alike shift explains the repeated structure only; the true one, everything
    /// that did not change.
    double agreement = 0.0;
    double reference_voxel = 0.0;     ///< voxel of the reference planes, m
    double seconds = 0.0;
    std::string BriefReport() const;
    std::string FullReport() const;
  };

  struct Result {
    SimilarityTransform transform;
    Summary summary;
  };

  /// True for a reference-frame position that must not take part in the fit (changed space).
  using Exclusion = std::function<bool(const Eigen::Vector3d&)>;

  RobustPointToPlaneIcp();
  ~RobustPointToPlaneIcp();

  Options& options() { return options_; }
  void setOptions(const Options& options) { options_ = options; }

  /// Thins the reference and fits its planes. Throws volchange::Error on a cloud too small to have planes.
  void setReference(const std::vector<Eigen::Vector3f>& reference);
  /// How well the reference's own planes constrain a rigid motion (see ConstraintStrength); the caller
  /// can refuse a degenerate scene before any fit.
  double referenceConstraintRatio(std::string* weakest_direction = nullptr) const;

  /// Refines \p initial (target -> reference). \p exclude is evaluated on the reference planes once and
  /// on the moved target samples at every step. Throws volchange::Error when too few samples find a
  /// plane, or the used surfaces leave a motion unconstrained.
  Result align(const std::vector<Eigen::Vector3f>& target, const SimilarityTransform& initial,
               const Exclusion& exclude = {}) const;

  /// Samples the target and fits its planes once, for several align(initial, exclude) calls (competing
  /// hypotheses, fits on parts of the scene). Throws volchange::Error on a target too small.
  void setTarget(const std::vector<Eigen::Vector3f>& target);
  /// Draws options().target_points samples afresh from both clouds (the same ones given to setReference()
  /// and setTarget()), keeping every plane: a denser fit of the same surfaces without refitting them.
  void resample(const std::vector<Eigen::Vector3f>& reference, const std::vector<Eigen::Vector3f>& target);
  /// align() on the target given to setTarget().
  Result align(const SimilarityTransform& initial, const Exclusion& exclude = {}) const;
  /// The Summary's figures of the target given to setTarget() at \p transform, without fitting.
  Result evaluate(const SimilarityTransform& transform, const Exclusion& exclude = {}) const;

 private:
  struct Reference;
  struct Target;
  std::unique_ptr<Target> prepareTarget(const std::vector<Eigen::Vector3f>& target) const;
  Result align(const Target& target, const SimilarityTransform& initial, const Exclusion& exclude,
               int max_iterations) const;
  Options options_;
  std::unique_ptr<Reference> reference_;
  std::unique_ptr<Target> target_;
};

}  // namespace volchange::registration
