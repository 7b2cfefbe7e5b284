#pragma once
/// \file
/// Global alignment of two dates that may be metres and degrees apart: FPFH features on a thinned copy
/// of each cloud, matched across the dates, then a sample consensus that trusts only the matches that
/// agree on one rigid (or similarity) motion. Changed parts of the scene give matches that agree with
/// nothing, so they lose the vote instead of pulling the answer.
///
/// \code
///   volchange::registration::CoarseAlignment coarse;
///   coarse.options().max_offset = 20.0;   // consumer GPS: dates within ~15 m
///   auto result = coarse.compute(reference_points, target_points);  // one local frame for both
///   std::cout << result.summary.BriefReport() << "\n";
///   // result.transform maps target points onto the reference to about one working voxel.
/// \endcode

#include <volchange/common/progress.h>
#include <volchange/registration/similarity_transform.h>

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace volchange::registration {

class CoarseAlignment {
 public:
  struct Options {
    TransformModel model = TransformModel::Rigid;
    /// Largest displacement of the target expected (m); hypotheses moving the target's centre further
    /// are rejected. 0 accepts any: right for clouds in unrelated frames, but a bound from what the
    /// georeferencing can be off by (10-15 m for consumer GPS) removes spurious look-alike matches.
    double max_offset = 0.0;
    /// Largest rotation expected (degrees). Georeferenced dates share gravity and north to a few
    /// degrees; 180 accepts any orientation but lets more spurious hypotheses compete.
    double max_rotation_degrees = 45.0;
    /// Largest relative scale change accepted by the Similarity model (0.1 = 10 %).
    double max_scale_change = 0.1;
    /// Working resolution: the voxel is chosen so that the reference keeps about this many points.
    /// More points make features of finer detail and a more precise start, and cost time roughly linearly.
    std::size_t working_points = 8000;
    /// Explicit working voxel (m); 0 chooses it from working_points.
    double voxel = 0.0;
    /// Feature radius in voxels. Larger sees more context (more distinctive on repetitive facades) but
    /// mixes more changed space into each feature.
    double feature_radius_voxels = 5.0;
    /// Distance (in voxels) under which a matched pair counts as agreeing with a hypothesis.
    double inlier_voxels = 1.5;
    /// Points whose local surface variation exceeds this are not used as keypoints (vegetation, noise).
    double max_surface_variation = 0.12;
    int max_iterations = 200000;
    /// Stop once a better hypothesis would have been drawn with this probability.
    double confidence = 0.9999;
    /// Refuse when less than this fraction of the target lies on the reference after the best
    /// hypothesis. Under it the clouds either do not overlap or have changed beyond recognition.
    double min_overlap = 0.2;
    std::uint32_t seed = 5489u;
    /// Worker threads, 0 = all cores. The result is the same bits whatever the number: every parallel
    /// loop writes only its own elements and every sum is taken in index order.
    int threads = 0;
    ProgressCallback progress;

    bool IsValid(std::string* error) const;
  };

  struct Summary {
    double voxel = 0.0;                    ///< working voxel (m)
    std::size_t reference_keypoints = 0;
    std::size_t target_keypoints = 0;
    std::size_t correspondences = 0;       ///< feature matches the consensus drew from
    std::size_t consensus = 0;             ///< matches agreeing with the chosen motion
    int iterations = 0;
    double overlap = 0.0;                  ///< fraction of target keypoints on the reference
    double seconds = 0.0;
    std::string BriefReport() const;
    std::string FullReport() const;
  };

  /// One distinct motion the consensus found, refined on its own agreeing matches.
  struct Hypothesis {
    SimilarityTransform transform;
    std::size_t votes = 0;  ///< matches agreeing with it
    double overlap = 0.0;   ///< fraction of the thinned target on the reference after it
  };

  struct Result {
    SimilarityTransform transform;  ///< target -> reference, in the frame the points were given in
    Summary summary;
    /// Every finalist, best overlap first (transform is the first's). On a repetitive site a look-alike
    /// shift (one bay, one parking row) is often among them: the caller refines and compares them.
    std::vector<Hypothesis> hypotheses;
  };

  Options& options() { return options_; }
  const Options& options() const { return options_; }
  void setOptions(const Options& options) { options_ = options; }

  /// Both clouds in one local frame. Throws volchange::Error when the options are invalid, a cloud is
  /// too small or featureless, or no hypothesis reaches min_overlap (the message says which).
  Result compute(const std::vector<Eigen::Vector3f>& reference, const std::vector<Eigen::Vector3f>& target) const;

 private:
  Options options_;
};

}  // namespace volchange::registration
