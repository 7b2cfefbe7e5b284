#pragma once
/// \file
/// Scene families beyond the demolition series, for measuring change detection on kinds of site and
/// sensor it was not developed on. Each generates one pair of survey dates with the same exact truth
/// as the demolition scene (per-point labels of the pair, analytic removed / added volumes) and the
/// nuisances of real surveys: scattered and clustered outliers, vegetation that moves, a registration
/// residual with a small rotation, occlusion holes, a point density that differs between the dates,
/// UTM-sized coordinates.
///
/// \code
///   volchange::scene::FamilyOptions options;   // the family's default size and sensor, seed 1
///   options.seed = 4;
///   const auto pair = volchange::scene::generateFamilyPair(volchange::scene::Family::Yard, options);
///   // pair.dates[0 and 1], pair.intervals[0]: reference_changed / target_changed, removed_m3, added_m3
///   options.no_change = true;                  // the same site surveyed twice: nothing changed
///   const auto control = volchange::scene::generateFamilyPair(volchange::scene::Family::Yard, options);
/// \endcode
///
/// The families (sample_data/README.md lists their objects and schedules):
/// - Yard: a car park and storage yard, flat, with many small objects (cars, containers, pallet
///   stacks, 1-6 m) of which some move to other bays, some leave and some arrive; UAV photogrammetry.
/// - AirborneLidar: sparse nadir airborne LiDAR (0.7-2.5 points/m^2 on the first date) over a block
///   of buildings on undulating ground; walls barely seen; buildings razed to the ground and built.
/// - Earthworks: smooth undulating ground with a graded stockpile pad: stockpiles grown, shrunk, new
///   and taken away, and an excavation dug into the undulating ground (no planes).
/// - Facade: a dense terrestrial / close-range survey (0.02-0.05 m spacing) of a facade: window
///   openings bricked up, balconies added, a storey added on top.
/// The truth follows demolition_scene.h: a surface point is changed iff its true position is farther
/// than tau = 3 noise + residual from the other date's true visible surface; vegetation never; an
/// outlier iff it lies in the changed volume; holes change no label.

#include <volchange/scene/demolition_scene.h>

#include <cstdint>
#include <string>

namespace volchange::scene {

enum class Family : std::uint8_t { Yard = 0, AirborneLidar = 1, Earthworks = 2, Facade = 3 };
constexpr int kFamilies = 4;
/// "yard", "airborne_lidar", "earthworks", "facade".
const char* familyName(Family family);
/// The family of that name; throws volchange::Error for an unknown one.
Family familyFromName(const std::string& name);

struct FamilyOptions {
  std::uint32_t seed = 1;
  /// The same geometry surveyed twice (new sampling, holes, outliers, residual, wind): no label is
  /// changed and both volumes are 0. The control of the family.
  bool no_change = false;
  /// Mean point spacing of the first date, m; 0 = the family's sensor, drawn from the seed
  /// (yard 0.15-0.25, LiDAR 0.63-1.2 (0.7-2.5 points/m^2), earthworks 0.2-0.35, facade 0.02-0.05).
  double point_spacing = 0.0;
  /// Second date's point density over the first's; 0 = drawn from the seed in [0.5, 2] (on a log scale).
  double density_ratio = 0.0;
  double outlier_fraction = 0.0075;     ///< outliers, fraction of points: half isolated, half clustered
  double hole_fraction = 0.03;          ///< occlusion holes, fraction of each date's visible area
  double registration_residual = 0.0;   ///< m; 0 = drawn from the seed in [0.01, 0.03]
  bool vegetation = true;               ///< trees whose crowns sway between the dates
  Eigen::Vector3d origin{486000.0, 4957000.0, 95.0};  ///< UTM-sized site origin
  ProgressCallback progress;

  /// False with a sentence in \p error when an option is out of range.
  bool IsValid(std::string* error) const;
};

/// One pair (dates[0] -> dates[1], one IntervalTruth) of the family. Deterministic in the options.
/// Series::options holds the survey parameters actually used (point_spacing of the first date,
/// noise_sigma, registration_residual).
Series generateFamilyPair(Family family, const FamilyOptions& options = {});

}  // namespace volchange::scene
