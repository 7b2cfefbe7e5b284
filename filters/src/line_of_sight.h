#pragma once
// Each point's direction toward the sensor that saw it, where a cloud says so: the free-space evidence of
// the point step ("did the other date see through where this point is") looks along it instead of the
// vertical, which is the line of sight of nadir surveys only (a street-level or oblique image set sees a
// facade, and what hides it, from the side).

#include <volchange/common/point_cloud.h>

#include "point_columns.h"

#include <Eigen/Core>

#include <cstddef>
#include <string>
#include <vector>

namespace volchange::detail {

/// What a cloud's normals (nx ny nz, or normal_x ...) say of its sensor.
struct SightFromNormals {
  std::vector<Eigen::Vector3f> sight;  ///< unit, one per point; empty when the normals are not used
  std::size_t sampled = 0;             ///< sampled point pairs on one surface (neighbours of a sample)
  double agreeing = 0.0;               ///< the share of them whose normals point to the same side
  std::string why;                     ///< what the normals showed, or why they are not used
};

/// The share of neighbouring points (on one surface, within \p radius) whose normals point to the same
/// side that makes a cloud's normals oriented toward its sensor: a dense matcher's (volchange densify
/// writes each point's normal facing the camera that matched it) or a scanner's. Normals fitted without
/// an orientation point either way of their surface: about half agree. Orientation toward one fixed
/// viewpoint (PCL's NormalEstimation about the origin) agrees too, and is taken for the sensor's: the
/// option HierarchicalOctreeComparator::Options::line_of_sight overrides.
constexpr double kOrientedShare = 0.9;

/// The normals of \p cloud as directions toward its sensor when they are oriented (kOrientedShare of a
/// sample of neighbour pairs within \p radius agree in sign), or when \p force; none when the cloud has
/// no normals, or a normal is not finite and non-zero (sight then stays empty and why says so).
SightFromNormals sightFromNormals(const PointCloud& cloud, float radius, bool force);

/// The axis a survey's surfaces face most, from a sample of \p points: the principal direction of the
/// normals of their planar neighbourhoods within \p radius (the mean of n n^T, whose sign does not
/// matter), with the share of that tensor's trace it holds (1: every plane faces it, 1/3: no axis).
/// A nadir survey's ground and roofs face up; a facade survey's walls face its sensor, and its sensor
/// looks along that axis (the generated facade family: its level axis, 0.70-0.76 of the trace).
struct FacingAxis {
  Eigen::Vector3f axis = Eigen::Vector3f::UnitZ();
  double share = 0.0;
};
FacingAxis facingAxis(const PointColumns& columns, const std::vector<Eigen::Vector3f>& points, float radius);
/// The share of the tensor over which the axis is the survey's: most of its surfaces face it (the facade
/// family 0.70-0.76, the nadir families 0.95-0.995, the demolition series 0.83-0.95; no axis 1/3).
constexpr double kFacingShare = 0.5;

}  // namespace volchange::detail
