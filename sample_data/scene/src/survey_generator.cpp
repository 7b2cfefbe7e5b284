#include "survey_generator.h"

#include "occlusion_holes.h"
#include "random_stream.h"
#include "surface_sampler.h"

#include <Eigen/Geometry>

#include <algorithm>

namespace volchange::scene::detail {

namespace {
constexpr std::uint64_t kPieceStream = 0x7069656365ULL;
constexpr std::uint64_t kOutlierStream = 0x6f75746cULL;
constexpr std::uint64_t kResidualStream = 0x72656769ULL;
constexpr std::uint64_t kEstimateStream = 0x65737469ULL;

/// Applies the misregistration and moves the point from the site frame into the cloud's frame.
struct SurveyFrame {
  Eigen::Matrix3d rotation;
  Eigen::Vector3d translation;
  Eigen::Vector3f toCloud(const Eigen::Vector3d& site_point) const {
    return (rotation * site_point + translation).cast<float>();
  }
};
}  // namespace

Eigen::Matrix4d registrationError(const SceneOptions& options, const SiteLayout& layout, int date) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  if (date == 0 || options.registration_residual <= 0.0) return m;
  RandomStream rng(options.seed, {kResidualStream, static_cast<std::uint64_t>(date)});
  const Eigen::Vector3d t = options.registration_residual * rng.unitVector();
  const Eigen::Vector3d axis = rng.unitVector();
  const double angle = 0.5 * options.registration_residual / layout.radius;
  m.topLeftCorner<3, 3>() = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
  m.topRightCorner<3, 1>() = t;
  return m;
}

SurveyDate generateSurveyDate(const SceneOptions& options, const SiteLayout& layout, const VisibleSurface& surface,
                              const SurveyParameters& parameters, const LabelSinks& sinks) {
  const int date = parameters.date;
  const std::uint64_t d = static_cast<std::uint64_t>(date);
  const SurfaceSampler sampler(layout, surface, options.vegetation, options.facade_density, options.seed, date,
                               options.crown_sway);
  const OcclusionHoles holes(sampler, layout, options.hole_fraction, options.vegetation, options.seed, date);

  SurveyDate out;
  out.registration_error = registrationError(options, layout, date);
  SurveyFrame frame{out.registration_error.topLeftCorner<3, 3>() * parameters.orientation,
                    out.registration_error.topRightCorner<3, 1>()};
  frame.translation += parameters.origin - parameters.shift;  // site frame -> cloud frame
  out.cloud.shift = parameters.shift;

  const double density = 1.0 / (parameters.spacing * parameters.spacing);
  {
    RandomStream rng(options.seed, {kEstimateStream, d});
    const double expected = sampler.visibleArea(rng, 20000, true) * density *
                            (1.0 - options.hole_fraction + 2.0 * options.outlier_fraction) * 1.02;
    const auto reserve = static_cast<std::size_t>(expected) + 1024;
    out.cloud.points.reserve(reserve);
    out.point_class.reserve(reserve);
    if (sinks.as_reference) sinks.as_reference->reserve(reserve);
    if (sinks.as_target) sinks.as_target->reserve(reserve);
  }

  const double tau = parameters.tau;
  auto push = [&](const Eigen::Vector3d& site_point, PointClass c, bool ref_changed, bool tgt_changed) {
    out.cloud.points.push_back(frame.toCloud(site_point));
    out.point_class.push_back(static_cast<std::uint8_t>(c));
    if (sinks.as_reference) sinks.as_reference->push_back(ref_changed ? 1 : 0);
    if (sinks.as_target) sinks.as_target->push_back(tgt_changed ? 1 : 0);
  };

  double candidates = 0.0, done = 0.0;
  for (const SurfacePiece& piece : sampler.pieces()) candidates += piece.area * piece.density * density;
  reportProgress(options.progress, parameters.stage, 0.0);
  for (const SurfacePiece& piece : sampler.pieces()) {
    RandomStream rng(options.seed, {kPieceStream, d, piece.key});
    const std::size_t n = rng.count(piece.area * piece.density * density);
    const bool vegetation = piece.point_class == PointClass::Vegetation;
    for (std::size_t k = 0; k < n; ++k) {
      if ((k & 0xfffff) == 0xfffff) reportProgress(options.progress, parameters.stage, std::min(1.0, (done + k) / candidates));
      const SurfaceSample s = sampler.sample(piece, rng);
      const double noise = options.noise_sigma * rng.normal();  // drawn for every candidate: see RandomStream
      if (!s.kept || holes.contains(s.point)) continue;
      // The truth is decided on the true position; vegetation is stable space whatever it does.
      const bool ref = !vegetation && sinks.next && sinks.next->distance(s.point, 2.0 * tau) > tau;
      const bool tgt = !vegetation && sinks.previous && sinks.previous->distance(s.point, 2.0 * tau) > tau;
      push(s.point + noise * s.normal, piece.point_class, ref, tgt);
    }
    done += static_cast<double>(n);
    reportProgress(options.progress, parameters.stage, std::min(1.0, done / candidates));
  }

  // Outliers: half isolated, floating 0.3-3 m off the surface; half in clusters of 4-12 points.
  RandomStream rng(options.seed, {kOutlierStream, d});
  const std::size_t surface_points = out.cloud.points.size();
  const std::size_t outliers = rng.count(options.outlier_fraction * static_cast<double>(surface_points));
  const auto everywhere = [](const SurfacePiece&) { return 1.0; };
  const auto any = [](const SurfaceSample&) { return true; };
  auto changedVolume = [&](const VisibleSurface* other, const Eigen::Vector3d& p) {
    return other && other->isInside(p) != surface.isInside(p);
  };
  std::size_t made = 0;
  while (made < outliers) {
    const SurfaceSample base = sampler.randomVisiblePoint(rng, everywhere, any);
    if (!base.kept) break;
    const bool isolated = rng.uniform() < 0.5;
    Eigen::Vector3d dir = rng.unitVector();
    if (dir.dot(base.normal) < 0.0) dir = -dir;  // the air side, where a false match floats
    const Eigen::Vector3d centre = base.point + (isolated ? rng.uniform(0.3, 3.0) : rng.uniform(0.3, 1.5)) * dir;
    const std::size_t members = isolated ? 1 : 4 + static_cast<std::size_t>(rng.uniform() * 9.0);
    for (std::size_t m = 0; m < members && made < outliers; ++m, ++made) {
      const Eigen::Vector3d p =
          isolated ? centre : centre + 0.12 * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
      push(p, PointClass::Outlier, changedVolume(sinks.next, p), changedVolume(sinks.previous, p));
    }
  }
  reportProgress(options.progress, parameters.stage, 1.0);
  return out;
}

}  // namespace volchange::scene::detail
