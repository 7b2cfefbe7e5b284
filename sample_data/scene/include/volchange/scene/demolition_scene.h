#pragma once
/// \file
/// Synthetic multi-date surveys of a multi-storey building being demolished, with the truth every
/// accuracy test and benchmark measures against: per-point change labels of each consecutive pair and
/// the analytic removed/added volumes of each interval.
///
/// \code
///   volchange::scene::SceneOptions options;   // 4 dates, 0.15 m spacing, every artefact on
///   options.scale = 0.5;                       // a quarter of the points, for a quick test
///   volchange::scene::Series series = volchange::scene::generateDemolitionSeries(options);
///   const auto& pair = series.intervals[0];    // dates[0] -> dates[1]
///   // pair.reference_changed[i] is the truth for series.dates[0].cloud.points[i], and so on.
///   volchange::scene::writeSeries(series, "out/demolition");   // manifest.csv, clouds, truth
/// \endcode
///
/// The truth (see sample_data/README.md for the full definition):
/// - a surface point is changed iff its true (noise-free, unregistered) position is farther than
///   IntervalTruth::tau from the true visible surface of the other date;
/// - vegetation points are never changed (crowns move with the wind, that is not change);
/// - an outlier is changed iff it lies inside the changed volume (removed or added material);
/// - occlusion holes remove points and change no label.

#include <volchange/common/point_cloud.h>
#include <volchange/common/progress.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace volchange::scene {

/// Every artefact has its own knob so a test can switch one off and see what it costs.
struct SceneOptions {
  std::uint32_t seed = 1;
  int dates = 4;                         ///< survey dates (2 .. kMaxDates)
  double point_spacing = 0.15;           ///< mean distance between surface samples, m
  double noise_sigma = 0.02;             ///< photogrammetric surface noise, m (Gaussian, along the normal)
  double hole_fraction = 0.04;           ///< area of per-date occlusion holes, fraction of each date's surface
  double outlier_fraction = 0.002;       ///< isolated outliers, fraction of points
  bool vegetation = true;                ///< trees whose crowns move a little between dates (not change)
  double registration_residual = 0.03;   ///< per-date rigid misregistration, m (translation, + matching rotation)
  Eigen::Vector3d origin{512000.0, 5403000.0, 120.0};  ///< UTM-sized site origin
  double scale = 1.0;                    ///< multiplies the site's size (and so the point count)

  // Added beyond the first contract.
  /// Point density on facades relative to roofs and ground: oblique views see walls less well. Lower
  /// values make facades harder for a density-based detector; 1 samples every surface alike.
  double facade_density = 0.7;
  /// Wind sway of the tree crowns between dates, m (crown top; less towards the trunk).
  double crown_sway = 0.15;
  /// The first survey date, ISO yyyy-mm-dd; the others follow at the scene's fixed 1-4 week intervals.
  std::string first_date = "2021-03-02";
  /// Called with "scene: date K of N" and the fraction of that date done; returning false cancels
  /// (volchange::Cancelled). A 20-million-point pair takes a minute or two.
  ProgressCallback progress;

  /// False with a sentence in \p error when an option is out of range.
  bool IsValid(std::string* error) const;
};

/// The scene has a fixed demolition schedule of kMaxDates - 1 intervals; SceneOptions::dates takes the
/// first dates of it.
constexpr int kMaxDates = 6;

/// What a point was sampled from (one per point, in SurveyDate::point_class).
enum class PointClass : std::uint8_t {
  Ground = 0,
  Building = 1,           ///< the building being demolished (storeys, slab, parapet, roof housing)
  NeighbourBuilding = 2,  ///< a building next door that never changes
  Vehicle = 3,            ///< a parked car that never moves
  Container = 4,          ///< a site container, added then taken away
  Rubble = 5,             ///< rubble heaps (pyramid frustums of revolution: truncated cones)
  Vegetation = 6,         ///< trunks and crowns: never change
  Outlier = 7,            ///< photogrammetric outliers, isolated or in small clusters
};
/// "ground", "building", ... "outlier".
const char* pointClassName(PointClass c);

/// The truth of one consecutive pair (from -> to = from + 1).
struct IntervalTruth {
  int from = 0;
  int to = 1;
  int days = 0;
  std::vector<std::uint8_t> reference_changed;  ///< one per point of dates[from].cloud: 1 = lies in changed space
  std::vector<std::uint8_t> target_changed;     ///< one per point of dates[to].cloud
  double removed_m3 = 0.0;                      ///< analytic volume that disappeared
  double added_m3 = 0.0;                        ///< analytic volume that appeared (rubble, scaffolding)
  /// Added: the label tolerance, m: a surface point closer than tau to the other date's true surface
  /// is unchanged. 3 * noise_sigma + registration_residual.
  double tau = 0.0;
};

struct SurveyDate {
  std::string date;  ///< ISO yyyy-mm-dd
  PointCloud cloud;  ///< global coordinates = points + shift (the shift is the site origin)
  // Added beyond the first contract.
  std::vector<std::uint8_t> point_class;  ///< one PointClass per point
  /// The misregistration this date was surveyed with, in the site frame (global - origin):
  /// p_surveyed = R * p_true + t with this 4x4 [R t; 0 1]. Identity for the first date, which is the
  /// fixed reference of a progressive registration.
  Eigen::Matrix4d registration_error = Eigen::Matrix4d::Identity();
};

struct Series {
  std::vector<SurveyDate> dates;
  std::vector<IntervalTruth> intervals;
  // Added beyond the first contract.
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< the site frame's origin (global)
  /// What generated it; point_spacing is the spacing actually used (generateDemolitionPair chooses it).
  SceneOptions options;
};

Series generateDemolitionSeries(const SceneOptions& options = {});

/// Added: just dates[interval] and dates[interval + 1] of the series (one IntervalTruth, from = 0,
/// to = 1), with the point spacing chosen so that the first cloud holds roughly \p points_per_cloud
/// points (options.point_spacing is ignored). For benchmarks at 500k, 5M, 20M points: memory is the
/// clouds themselves plus 2 bytes a point. The default pair (interval 1) removes two storeys and a
/// whole wing and adds a rubble heap.
Series generateDemolitionPair(const SceneOptions& options, std::size_t points_per_cloud, int interval = 1);

/// Writes DIR/manifest.csv (date,path), one cloud per date, DIR/truth.json (volumes, days, counts) and
/// the per-point labels of every interval under DIR/truth/. Files are written atomically.
/// \p cloud_extension chooses the cloud format ("las": 20 bytes a point; "ply": binary, double).
void writeSeries(const Series& series, const std::string& dir, const std::string& cloud_extension = "las");

/// Reads what writeSeries wrote (clouds and truth).
Series readSeries(const std::string& dir);

}  // namespace volchange::scene
