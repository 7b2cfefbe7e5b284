#pragma once
// One survey date: what a UAV photogrammetric survey gives of the site that day (visible surface,
// noise along the normal, occlusion holes, outliers, crowns in the wind, a small misregistration), with
// the truth labels of the point for the intervals it takes part in.

#include "site_layout.h"
#include "visible_surface.h"

#include <volchange/scene/demolition_scene.h>

#include <cstdint>
#include <string>
#include <vector>

namespace volchange::scene::detail {

/// Where the labels of a date's points go: as the reference of (date -> next) and as the target of
/// (previous -> date). A null surface means no such interval.
struct LabelSinks {
  const VisibleSurface* previous = nullptr;
  std::vector<std::uint8_t>* as_target = nullptr;
  const VisibleSurface* next = nullptr;
  std::vector<std::uint8_t>* as_reference = nullptr;
};

struct SurveyParameters {
  int date = 0;              ///< index in the schedule
  double spacing = 0.15;     ///< the point spacing actually used
  double tau = 0.09;
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();  ///< the cloud's shift (global)
  Eigen::Vector3d origin = Eigen::Vector3d::Zero(); ///< the site frame's origin (global)
  /// Turns the layout's frame into the site frame before the misregistration: a layout built lying
  /// down (a facade as a height field) is stood up by it. Identity for the demolition scene.
  Eigen::Matrix3d orientation = Eigen::Matrix3d::Identity();
  std::string stage;                                ///< progress stage name
};

/// The misregistration of \p date (identity for date 0): a translation of length
/// options.registration_residual in a random direction and a rotation about the site origin of
/// 0.5 * residual / layout.radius radians about a random axis, so a point moves 1 to 1.5 residuals.
Eigen::Matrix4d registrationError(const SceneOptions& options, const SiteLayout& layout, int date);

SurveyDate generateSurveyDate(const SceneOptions& options, const SiteLayout& layout, const VisibleSurface& surface,
                              const SurveyParameters& parameters, const LabelSinks& sinks);

}  // namespace volchange::scene::detail
