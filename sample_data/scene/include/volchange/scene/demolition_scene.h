#pragma once
/// \file
/// Synthetic multi-date surveys of a multi-storey building being demolished, with the truth every
/// accuracy test and benchmark measures against: per-point change labels of each consecutive pair and
/// the analytic removed/added volumes of each interval.

#include <volchange/common/point_cloud.h>

#include <cstdint>
#include <string>
#include <vector>

namespace volchange::scene {

/// Every artefact has its own knob so a test can switch one off and see what it costs.
struct SceneOptions {
  std::uint32_t seed = 1;
  int dates = 4;                         ///< survey dates (>= 2)
  double point_spacing = 0.15;           ///< mean distance between surface samples, m
  double noise_sigma = 0.02;             ///< photogrammetric surface noise, m (Gaussian, along the normal)
  double hole_fraction = 0.04;           ///< area of per-date occlusion holes, fraction of each date's surface
  double outlier_fraction = 0.002;       ///< isolated outliers, fraction of points
  bool vegetation = true;                ///< trees whose crowns move a little between dates (not change)
  double registration_residual = 0.03;   ///< per-date rigid misregistration, m (translation, + matching rotation)
  Eigen::Vector3d origin{512000.0, 5403000.0, 120.0};  ///< UTM-sized site origin
  double scale = 1.0;                    ///< multiplies the site's size (and so the point count)
};

/// The truth of one consecutive pair (from -> to = from + 1).
struct IntervalTruth {
  int from = 0;
  int to = 1;
  int days = 0;
  std::vector<std::uint8_t> reference_changed;  ///< one per point of dates[from].cloud: 1 = lies in changed space
  std::vector<std::uint8_t> target_changed;     ///< one per point of dates[to].cloud
  double removed_m3 = 0.0;                      ///< analytic volume that disappeared
  double added_m3 = 0.0;                        ///< analytic volume that appeared (rubble, scaffolding)
};

struct SurveyDate {
  std::string date;  ///< ISO yyyy-mm-dd
  PointCloud cloud;  ///< global coordinates = points + shift (the shift is the site origin)
};

struct Series {
  std::vector<SurveyDate> dates;
  std::vector<IntervalTruth> intervals;
};

Series generateDemolitionSeries(const SceneOptions& options = {});

/// Writes DIR/manifest.csv (date,path), one cloud per date, DIR/truth.json (volumes, days, counts) and
/// the per-point labels of every interval under DIR/truth/. Files are written atomically.
void writeSeries(const Series& series, const std::string& dir);

/// Reads what writeSeries wrote (clouds and truth).
Series readSeries(const std::string& dir);

}  // namespace volchange::scene
