#include <volchange/scene/family_scene.h>

#include "family_site.h"
#include "survey_generator.h"
#include "visible_surface.h"

#include <volchange/common/error.h>

#include <cmath>
#include <sstream>

namespace volchange::scene {

using namespace detail;

namespace {
constexpr std::uint64_t kSiteStream = 0x66616d696c79ULL;
constexpr std::uint64_t kSurveyStream = 0x73757276ULL;
const char* const kNames[kFamilies] = {"yard", "airborne_lidar", "earthworks", "facade"};
}  // namespace

const char* familyName(Family family) { return kNames[static_cast<int>(family)]; }

Family familyFromName(const std::string& name) {
  for (int f = 0; f < kFamilies; ++f)
    if (name == kNames[f]) return static_cast<Family>(f);
  throw Error("unknown scene family '" + name + "' (expected yard, airborne_lidar, earthworks or facade)");
}

bool FamilyOptions::IsValid(std::string* error) const {
  std::ostringstream why;
  if (!(point_spacing >= 0.0)) why << "point_spacing must be >= 0 m (0: the family's sensor)";
  else if (!(density_ratio == 0.0 || (density_ratio >= 0.1 && density_ratio <= 10.0)))
    why << "density_ratio must be 0 (drawn) or in [0.1, 10] (got " << density_ratio << ")";
  else if (!(outlier_fraction >= 0.0 && outlier_fraction < 0.5)) why << "outlier_fraction must be in [0, 0.5)";
  else if (!(hole_fraction >= 0.0 && hole_fraction < 0.5)) why << "hole_fraction must be in [0, 0.5)";
  else if (!(registration_residual >= 0.0)) why << "registration_residual must be >= 0 m (0: drawn)";
  else if (!origin.allFinite()) why << "origin must be finite";
  if (why.str().empty()) return true;
  if (error) *error = why.str();
  return false;
}

Series generateFamilyPair(Family family, const FamilyOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw Error("family options: " + error);
  RandomStream rng(options.seed, {kSiteStream, static_cast<std::uint64_t>(family)});
  FamilySite site;
  switch (family) {
    case Family::Yard: site = makeYardSite(rng); break;
    case Family::AirborneLidar: site = makeAirborneSite(rng); break;
    case Family::Earthworks: site = makeEarthworksSite(rng); break;
    case Family::Facade: site = makeFacadeSite(rng); break;
  }
  // The survey's draws have a stream of their own, so the site is the same whatever is asked of them.
  RandomStream survey(options.seed, {kSurveyStream, static_cast<std::uint64_t>(family)});
  const double drawn_ratio = std::exp(survey.uniform(std::log(0.5), std::log(2.0)));
  const double drawn_residual = survey.uniform(0.01, 0.03);
  const double ratio = options.density_ratio > 0.0 ? options.density_ratio : drawn_ratio;
  const double spacing = options.point_spacing > 0.0 ? options.point_spacing : site.spacing;

  // The control: date 1 is date 0's site again.
  const SiteState before = site.layout.stateAt(0);
  const SiteState after = options.no_change ? before : site.layout.stateAt(1);
  const Terrain& after_terrain = options.no_change ? site.layout.terrain : site.after_terrain;
  const VisibleSurface surfaces[2] = {VisibleSurface(site.layout.terrain, before), VisibleSurface(after_terrain, after)};

  SceneOptions scene;
  scene.seed = options.seed;
  scene.dates = 2;
  scene.point_spacing = spacing;
  scene.noise_sigma = site.noise_sigma;
  scene.hole_fraction = options.hole_fraction;
  scene.outlier_fraction = options.outlier_fraction;
  scene.vegetation = options.vegetation;
  scene.registration_residual = options.registration_residual > 0.0 ? options.registration_residual : drawn_residual;
  scene.origin = options.origin;
  scene.facade_density = site.facade_density;
  scene.crown_sway = site.crown_sway;
  scene.progress = options.progress;

  Series series;
  series.origin = options.origin;
  series.options = scene;
  series.intervals.resize(1);
  IntervalTruth& truth = series.intervals[0];
  truth.days = 14;
  truth.tau = 3.0 * scene.noise_sigma + scene.registration_residual;
  if (!options.no_change) {
    const IntervalVolumes v = analyticVolumes(site.layout, 0, 1);
    truth.removed_m3 = v.removed_m3;
    truth.added_m3 = v.added_m3;
    for (const Pit& p : site.after_terrain.pits) truth.removed_m3 += p.volume();
    for (const Pit& p : site.layout.terrain.pits) truth.removed_m3 -= p.volume();
  }

  SurveyParameters parameters;
  parameters.tau = truth.tau;
  parameters.origin = options.origin;
  parameters.shift = options.origin.array().round().matrix();
  parameters.orientation = site.orientation;
  const char* dates[2] = {"2022-05-03", "2022-05-17"};
  for (int i = 0; i < 2; ++i) {
    LabelSinks sinks;
    if (i == 0) {
      sinks.next = &surfaces[1];
      sinks.as_reference = &truth.reference_changed;
    } else {
      sinks.previous = &surfaces[0];
      sinks.as_target = &truth.target_changed;
    }
    parameters.date = i;
    parameters.spacing = i == 0 ? spacing : spacing / std::sqrt(ratio);
    parameters.stage = std::string("scene ") + familyName(family) + ": date " + std::to_string(i + 1) + " of 2";
    SurveyDate date = generateSurveyDate(scene, site.layout, surfaces[i], parameters, sinks);
    date.date = dates[i];
    series.dates.push_back(std::move(date));
  }
  return series;
}

namespace detail {

int addBox(SiteLayout& layout, const Eigen::Vector3d& min, const Eigen::Vector3d& max, PointClass kind, int first,
           int gone) {
  const int id = static_cast<int>(layout.boxes.size());
  layout.boxes.push_back({min, max, kind, id, first, gone});
  return id;
}

void addHeap(SiteLayout& layout, const Eigen::Vector2d& centre, double base_radius, double top_radius, double height,
             int pile, int first, int gone) {
  layout.heaps.push_back({centre, base_radius, top_radius, height, static_cast<int>(layout.heaps.size()), pile, first, gone});
}

FamilySite sensor(RandomStream& rng, double spacing_min, double spacing_max, double noise_min, double noise_max,
                  double facade_density, double crown_sway) {
  FamilySite site;
  site.spacing = rng.uniform(spacing_min, spacing_max);  // first: the draws' order is the seed's site
  site.noise_sigma = rng.uniform(noise_min, noise_max);
  site.facade_density = facade_density;
  site.crown_sway = crown_sway;
  return site;
}

void addTree(SiteLayout& layout, double x, double y, double trunk_radius, double crown_z, double crown_radius,
             double crown_half_height) {
  Tree t;
  t.base = Eigen::Vector3d(x, y, layout.terrain.height(x, y));
  t.trunk_radius = trunk_radius;
  t.crown_centre = t.base + Eigen::Vector3d(0.0, 0.0, crown_z);
  t.crown_radii = Eigen::Vector3d(crown_radius, crown_radius, crown_half_height);
  layout.trees.push_back(t);
}

void setGround(SiteLayout& layout, const Eigen::Vector2d& extent_min, const Eigen::Vector2d& extent_max,
               const Eigen::Vector2d& pad_min, const Eigen::Vector2d& pad_max, double blend, double scale) {
  layout.extent_min = extent_min;
  layout.extent_max = extent_max;
  layout.radius = 0.5 * (extent_max - extent_min).norm();
  layout.terrain.pad_min = pad_min;
  layout.terrain.pad_max = pad_max;
  layout.terrain.blend = blend;
  layout.terrain.scale = scale;
}

}  // namespace detail

}  // namespace volchange::scene
