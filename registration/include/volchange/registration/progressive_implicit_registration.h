#pragma once
/// \file
/// Progressive implicit registration of multi-date image blocks: date 1 by a free-network bundle
/// adjustment put on the GPS by a robust similarity; each later date against the previous one held fixed,
/// with tie points matched only between the new date and the previous one (and within the new date), so
/// that every date lands in the first date's frame to the pixel, without ground control.
///
/// \code
///   volchange::registration::ProgressiveImplicitRegistration reg;
///   ProgressiveImplicitRegistration::Options opt;
///   opt.progress = volchange::terminalProgress();
///   reg.setOptions(opt);
///   for (const DateInput& d : dates) {
///     const DateSummary& s = reg.addDate(d);     // earlier dates are not touched
///     std::cout << s.BriefReport() << "\n";
///   }
///   const ImageBlock& date2 = reg.date(1);       // poses, calibration, tie points of date 2
/// \endcode

#include <volchange/common/progress.h>
#include <volchange/registration/cross_date_consensus.h>
#include <volchange/registration/feature_matching.h>
#include <volchange/registration/image_block.h>
#include <volchange/registration/image_features.h>
#include <volchange/registration/incremental_reconstruction.h>
#include <volchange/registration/pose_checks.h>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace volchange::registration {

/// How dates are put in one frame. Progressive is the method; the others are there to compare with.
enum class RegistrationStrategy {
  Progressive,     ///< date i+1 against date i held fixed
  JointAdjustment, ///< one bundle adjustment over all dates, re-solved when a date is added
  IndependentGps,  ///< each date alone, put on its own GPS by a similarity
};

const char* strategyName(RegistrationStrategy strategy);

/// Whether a new date's images are adjusted with the previous date's calibration
/// (ProgressiveImplicitRegistration::Options::calibration_sharing).
enum class CalibrationSharing { PerDate, Shared, Auto };

/// One image of a new date.
struct ImageInput {
  std::string path;
  std::string name;  ///< as written in the outputs; the file name when empty
  PositionPrior prior;
  /// Focal length in pixels of the original image (EXIF or the user's); the long side x
  /// Options::default_focal_factor when unset.
  std::optional<double> focal_px;
  /// Principal point in pixels of the original image (OpenCV's convention: (0, 0) the centre of the
  /// top-left pixel), from a calibration; the image centre when unset. Self-calibration holds it there
  /// (BundleAdjustmentOptions::refine_principal_point).
  std::optional<Eigen::Vector2d> principal_point_px;
};

struct DateInput {
  std::string name;
  std::vector<ImageInput> images;
};

struct DateSummary {
  std::string name;
  int images_given = 0;
  int images_registered = 0;
  int tie_points = 0;
  int cross_date_tie_points = 0;  ///< tie points with observations in this date and the previous one
  int observations_rejected = 0;
  int pairs_matched = 0;          ///< candidate pairs with enough verified matches
  int pairs_tried = 0;
  double reprojection_rmse_px = 0.0;  ///< working pixels
  int initial_pairs_tried = 0;
  /// Bundle adjustments Ceres failed (the block was put back) and the linear-solver failures it logged
  /// (handled by its damping): counted here, never printed by Ceres.
  int failed_adjustments = 0;
  int linear_solver_failures = 0;
  double seconds = 0.0;
  int gps_inliers = 0;            ///< images the datum similarity kept (date 1, independent strategy)
  double gps_rmse_m = 0.0;
  /// The datum's rotation about the axis the kept GPS positions fix worst, 1 sigma in degrees
  /// (weakestRotationSigmaDegrees at the priors' median sigma): a single flight line leaves its roll to this.
  double datum_rotation_sigma_deg = 0.0;
  PoseCheckResult checks;
  CrossDateConsensus consensus;   ///< which motion between the dates the date follows (later dates only)
  /// Positions of the accepted cross-date tie points, for the change-aware checks of callers and tests.
  std::vector<Eigen::Vector3d> cross_date_points;
  std::string reconstruction;     ///< ReconstructionSummary::FullReport
  std::string adjustment;         ///< the final BundleAdjustmentSummary::FullReport

  std::string BriefReport() const;
  std::string FullReport() const;
};

class ProgressiveImplicitRegistration {
 public:
  struct Options {
    RegistrationStrategy strategy = RegistrationStrategy::Progressive;
    FeatureOptions features;
    MatchingOptions matching;
    ReconstructionOptions reconstruction;
    PoseCheckOptions checks;
    /// Each image is matched with this many nearest images of its date (by GPS). More pairs find more
    /// tie points in oblique blocks, at a cost linear in this number.
    int neighbours_within = 10;
    /// ... and with this many nearest images of the previous date.
    int neighbours_across = 10;
    /// A date whose images hold at most this many pixels together (at their original size, judged from
    /// its first image) is measured at the original size, whatever features.max_image_size says: a small
    /// block rests on few tie points, and a tie point measured at full resolution is more precise
    /// (Strecha Herz-Jesus, 4 images of 6.3 Mpx a date: date-2 rotation 0.766 -> 0.525 deg). A large date
    /// keeps max_image_size, which bounds its time. The default is what 100 images of 2000 x 1500 px
    /// hold, the size at which a 100-image date registers in 10 minutes on 2 cores; 0 applies
    /// max_image_size to every date.
    double full_size_pixels = 3.0e8;
    /// Initial focal length as a multiple of the long side when neither EXIF nor the user gives one
    /// (1.2: a 45-degree lens, typical of UAV cameras); self-calibration refines it.
    double default_focal_factor = 1.2;
    /// Progressive strategy: which calibration the new date's images are adjusted with. A camera of the
    /// new date with the previous date's image size and a focal prior within 5% of that date's
    /// calibrated focal length may be the same camera. Shared: the new images take the previous date's
    /// calibration, held. PerDate: each date self-calibrates. Auto (the default): the date self-calibrates,
    /// then is adjusted again with the previous date's calibration, which it keeps unless its own
    /// calibration explains the new images clearly better (reprojection RMSE lower by more than
    /// shared_calibration_tolerance). A date calibrated alone, with date i held fixed, lets its focal
    /// length and distortion trade off against its poses (Strecha entry-P10 halves: date-2 median centre
    /// error 89.5 mm per date, 67.5 mm shared, 61.1 mm with the true intrinsics); a lens that changed
    /// between the surveys (refocused, a zoom moved: the generated survey's 3% focal and k1 steps) shows in
    /// the residuals and keeps its own.
    CalibrationSharing calibration_sharing = CalibrationSharing::Auto;
    /// Auto: the relative increase of the new date's reprojection RMSE that the previous date's
    /// calibration may cost. A camera model that is right for both dates costs a few parameters' worth
    /// (0.01-0.1% on the Strecha sets, both splits); a changed lens costs the part of its change the poses
    /// cannot absorb (the generated survey's 3% focal and k1 steps: 0.29 -> 0.56 px, +94%).
    double shared_calibration_tolerance = 0.05;
    /// Threads for feature extraction and matching (the results do not depend on it).
    int num_threads = 2;
    ProgressCallback progress;

    bool IsValid(std::string* error) const;
  };

  void setOptions(const Options& options);
  const Options& options() const { return options_; }

  /// Extracts, matches and registers a new date, and returns its summary. An image that cannot be
  /// registered keeps registered == false and a note saying why (no matches, too few tie points or PnP
  /// inliers, contradicted by the fixed date); the date goes on without it. Throws volchange::Error when
  /// no image of the date is registered (saying what was tried and why each image failed) or it has no
  /// image.
  const DateSummary& addDate(const DateInput& date);

  /// Adds a date registered elsewhere (a COLMAP model, an earlier run) as the reference for the next
  /// one: its images must be registered; features are extracted from image paths when missing.
  void addRegisteredDate(const std::string& name, ImageBlock model);

  int dateCount() const { return static_cast<int>(dates_.size()); }
  const ImageBlock& date(int index) const { return dates_.at(index); }
  const std::string& dateName(int index) const { return names_.at(index); }
  const std::vector<DateSummary>& summaries() const { return summaries_; }

 private:
  ImageBlock makeNewDate(const DateInput& date, int date_index) const;
  /// Extracts the features of \p images of \p block, all of one date (see Options::full_size_pixels).
  void extractFeatures(ImageBlock& block, const std::vector<int>& images) const;
  void matchPairs(ImageBlock& block, const std::vector<std::pair<int, int>>& pairs, DateSummary* summary) const;
  void registerAlone(ImageBlock& block, DateSummary* summary) const;
  void registerAgainstFixed(ImageBlock& block, DateSummary* summary) const;
  /// CalibrationSharing::Auto: the new date's images (not fixed) adjusted with the matching camera of
  /// the previous date, kept or put back by their RMSE; returns what was decided.
  std::string adoptPreviousCalibration(ImageBlock& block, int camera_offset, ReconstructionSummary* rec) const;
  void registerJointly(ImageBlock& block, DateSummary* summary);

  Options options_;
  std::vector<ImageBlock> dates_;
  std::vector<std::string> names_;
  std::vector<DateSummary> summaries_;
  /// Verified matches by image paths: the joint strategy matches the earlier dates' pairs again on every
  /// new date otherwise. Cleared by setOptions.
  mutable std::map<std::pair<std::string, std::string>, FeatureMatches> match_cache_;
};

/// The images of \p date in \p block, their cameras, and the tie points with at least two observations
/// in them (observations in other dates' images dropped), renumbered as a block of its own.
ImageBlock extractDate(const ImageBlock& block, int date);

}  // namespace volchange::registration
