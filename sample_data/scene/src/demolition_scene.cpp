#include <volchange/scene/demolition_scene.h>

#include "iso_date.h"
#include "random_stream.h"
#include "site_layout.h"
#include "surface_sampler.h"
#include "survey_generator.h"
#include "visible_surface.h"

#include <volchange/common/error.h>

#include <cmath>
#include <memory>
#include <sstream>

namespace volchange::scene {

using namespace detail;

const char* pointClassName(PointClass c) {
  switch (c) {
    case PointClass::Ground: return "ground";
    case PointClass::Building: return "building";
    case PointClass::NeighbourBuilding: return "neighbour_building";
    case PointClass::Vehicle: return "vehicle";
    case PointClass::Container: return "container";
    case PointClass::Rubble: return "rubble";
    case PointClass::Vegetation: return "vegetation";
    case PointClass::Outlier: return "outlier";
  }
  return "unknown";
}

bool SceneOptions::IsValid(std::string* error) const {
  std::ostringstream why;
  if (dates < 2 || dates > kMaxDates) why << "dates must be 2.." << kMaxDates << " (got " << dates << ")";
  else if (!(point_spacing > 0.0)) why << "point_spacing must be > 0 m (got " << point_spacing << ")";
  else if (!(scale > 0.0)) why << "scale must be > 0 (got " << scale << ")";
  else if (point_spacing > 2.0 * scale) why << "point_spacing " << point_spacing << " m is too coarse for scale " << scale;
  else if (!(noise_sigma >= 0.0)) why << "noise_sigma must be >= 0 m";
  else if (!(hole_fraction >= 0.0 && hole_fraction < 0.5)) why << "hole_fraction must be in [0, 0.5)";
  else if (!(outlier_fraction >= 0.0 && outlier_fraction < 0.5)) why << "outlier_fraction must be in [0, 0.5)";
  else if (!(registration_residual >= 0.0)) why << "registration_residual must be >= 0 m";
  else if (!(facade_density > 0.0 && facade_density <= 1.0)) why << "facade_density must be in (0, 1]";
  else if (!(crown_sway >= 0.0)) why << "crown_sway must be >= 0 m";
  else if (!origin.allFinite()) why << "origin must be finite";
  else {
    try {
      daysFromIsoDate(first_date);
    } catch (const Error& e) {
      why << "first_date: " << e.what();
    }
  }
  if (why.str().empty()) return true;
  if (error) *error = why.str();
  return false;
}

namespace {

void validate(const SceneOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw Error("scene options: " + error);
}

/// Dates [first, first + count) of the schedule, with the truth of each consecutive pair among them.
Series generateDates(const SceneOptions& options, int first, int count, double spacing) {
  const SiteLayout layout = makeSiteLayout(options.scale);
  std::vector<std::unique_ptr<VisibleSurface>> surfaces;
  for (int i = 0; i < count; ++i)
    surfaces.push_back(std::make_unique<VisibleSurface>(layout.terrain, layout.stateAt(first + i)));

  Series series;
  series.origin = options.origin;
  series.options = options;
  series.options.point_spacing = spacing;
  const double tau = 3.0 * options.noise_sigma + options.registration_residual;
  long day = daysFromIsoDate(options.first_date);
  for (int i = 0; i < first; ++i) day += intervalDays(i);

  series.intervals.resize(static_cast<std::size_t>(count - 1));
  for (int i = 0; i + 1 < count; ++i) {
    IntervalTruth& t = series.intervals[static_cast<std::size_t>(i)];
    t.from = i;
    t.to = i + 1;
    t.days = intervalDays(first + i);
    t.tau = tau;
    const IntervalVolumes v = analyticVolumes(layout, first + i, first + i + 1);
    t.removed_m3 = v.removed_m3;
    t.added_m3 = v.added_m3;
  }

  SurveyParameters parameters;
  parameters.spacing = spacing;
  parameters.tau = tau;
  parameters.origin = options.origin;
  parameters.shift = options.origin.array().round().matrix();
  for (int i = 0; i < count; ++i) {
    LabelSinks sinks;
    if (i > 0) {
      sinks.previous = surfaces[static_cast<std::size_t>(i - 1)].get();
      sinks.as_target = &series.intervals[static_cast<std::size_t>(i - 1)].target_changed;
    }
    if (i + 1 < count) {
      sinks.next = surfaces[static_cast<std::size_t>(i + 1)].get();
      sinks.as_reference = &series.intervals[static_cast<std::size_t>(i)].reference_changed;
    }
    parameters.date = first + i;
    parameters.stage = "scene: date " + std::to_string(i + 1) + " of " + std::to_string(count);
    SurveyDate date = generateSurveyDate(options, layout, *surfaces[static_cast<std::size_t>(i)], parameters, sinks);
    date.date = isoDateFromDays(day);
    if (i + 1 < count) day += intervalDays(first + i);
    series.dates.push_back(std::move(date));
  }
  return series;
}

}  // namespace

Series generateDemolitionSeries(const SceneOptions& options) {
  validate(options);
  return generateDates(options, 0, options.dates, options.point_spacing);
}

Series generateDemolitionPair(const SceneOptions& options, std::size_t points_per_cloud, int interval) {
  validate(options);
  if (interval < 0 || interval + 1 >= kMaxDates)
    throw Error("scene pair: interval must be 0.." + std::to_string(kMaxDates - 2) + " (got " + std::to_string(interval) + ")");
  if (points_per_cloud < 1000) throw Error("scene pair: ask for at least 1000 points per cloud");
  // The spacing that puts points_per_cloud on the first date's visible surface (holes and outliers
  // included), from an estimate of its area at each piece's relative density.
  const SiteLayout layout = makeSiteLayout(options.scale);
  const VisibleSurface surface(layout.terrain, layout.stateAt(interval));
  const SurfaceSampler sampler(layout, surface, options.vegetation, options.facade_density, options.seed, interval,
                               options.crown_sway);
  RandomStream rng(options.seed, {0x70616972ULL, static_cast<std::uint64_t>(interval)});
  const double area = sampler.visibleArea(rng, 200000, true) * (1.0 - options.hole_fraction) *
                      (1.0 + options.outlier_fraction);
  const double spacing = std::sqrt(area / static_cast<double>(points_per_cloud));
  return generateDates(options, interval, 2, spacing);
}

}  // namespace volchange::scene
