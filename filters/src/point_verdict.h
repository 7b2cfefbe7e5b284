#pragma once
// The point step of the detector: whether a point of one date is changed, judged from the other date's
// points around it (the rules are in hierarchical_octree_comparator.h).

#include "point_columns.h"

#include <volchange/filters/hierarchical_octree_comparator.h>

#include <Eigen/Core>

#include <cstddef>

namespace volchange::detail {

/// The distances of the point step, m.
struct PointStepScales {
  float surface_distance = 0.0f;  ///< r
  float plane_distance = 0.0f;
  float leaf = 0.0f;              ///< the finest voxel's edge
  double max_hole_size = 0.0;     ///< 0 = no hole test
  float column_size = 0.0f;
  std::size_t evidence_points = 0;
  /// A point with fewer points of its own date than this within two surface distances stands alone in
  /// free space (an outlier, a few of a cluster): never change. 0 = no such test.
  std::size_t isolated_below = 0;
  /// The median count of a point's own date's points within two surface distances: what a surface holds
  /// there. 0 = unknown.
  std::size_t surface_points = 0;
  /// The same median over the judged date's own points alone: what a surface of that date holds at its
  /// own spacing (the dates' densities differ by x0.5 to x2). 0 = unknown.
  std::size_t own_surface_points = 0;
  /// The same median over the other date's points alone. 0 = unknown.
  std::size_t other_surface_points = 0;
  /// How far along a point's normal the other date's displaced surface is looked for, m; 0 = not.
  float displacement_reach = 0.0f;
  /// How far along a point's line of sight (see PointVerdict::judge) the other date's surfaces are
  /// looked for, in front of the point and behind it, m; 0 = not.
  float sight_reach = 0.0f;
  /// The axis the judged date's surfaces face most (see facingAxis), sign arbitrary; zero = unknown.
  Eigen::Vector3f facing_axis = Eigen::Vector3f::Zero();
  /// PointRule bits switched off (ablation studies).
  unsigned disabled = 0;
};

using PointRule = HierarchicalOctreeComparator::PointRule;

enum class Verdict { Unchanged, Changed, NoEvidence };

/// Judges the points of one date (\p own) against the other date (\p other). Each point's own plane
/// fit, which the hole, wall and clutter tests all look at, is computed once and only when one of
/// them is reached.
class PointVerdict {
 public:
  PointVerdict(const PointColumns& own, const PointColumns& other, const PointStepScales& scales);

  struct Result {
    Verdict verdict = Verdict::Unchanged;
    bool changed = false;  ///< Changed and not moving clutter
  };
  /// With \p seen_from (unit, from p toward the sensor that saw it) pointing sideways or down, the
  /// free-space evidence is looked for along it first (see alongSight), then in the column.
  Result judge(const Eigen::Vector3f& p, const Eigen::Vector3f* seen_from = nullptr) const;
  /// Whether p, seen from above (the date's surfaces face up), stands on a sparse wall under a roof of its
  /// own date that the other date lacks (underRoofOfOneDate), not in a knot denser than the surface: a
  /// razed or new building's wall, sampled as sparsely as outliers are, which no outlier rule clears.
  bool onSparseWall(const Eigen::Vector3f& p) const;

 private:
  /// p's own neighbourhood over two surface distances, fitted on first use.
  class OwnSurface;
  /// The other date's first surface over p, found on first use.
  class CoverAbove;

  bool surfaceMoved(const Eigen::Vector3f& p, OwnSurface& mine, CoverAbove& cover) const;
  /// Whether p's vertical may be its line of sight: always on a date seen from above (its facing axis
  /// vertical or unknown); on a date surveyed along a level axis, where p's own date holds nothing over p
  /// in its column (a roof's top, not a wall or an underside).
  bool seenFromAbove(const Eigen::Vector3f& p) const;
  bool levelInColumn(const Eigen::Vector3f& p, float band) const;
  bool wallMayHide(const Eigen::Vector3f& p) const;
  bool hiddenBehindWall(const Eigen::Vector3f& p, OwnSurface& mine, CoverAbove& cover) const;
  bool bracketed(const Eigen::Vector3f& p, const PointColumns::LocalSurface& mine) const;
  bool bracketedAlongPlane(const PointColumns::LocalSurface& mine, const Eigen::Vector3f& p) const;
  bool bracketedAtHeight(const Eigen::Vector3f& p) const;
  bool wallGoesOnAbove(CoverAbove& cover, const PointColumns::LocalSurface& mine) const;
  bool roofAbove(const Eigen::Vector3f& p, CoverAbove& cover) const;
  bool newOver(const Eigen::Vector3f& p, const PointColumns::LocalSurface& c, int radii) const;
  bool movingClutter(const Eigen::Vector3f& p, OwnSurface& mine) const;
  /// Whether the other date's first surface under p (within the surface distance of p's vertical, or
  /// the radius that holds kPlaneCylinderPoints of a sparser other date's surface) is a level plane:
  /// its nadir view passed through p's place.
  bool levelSurfaceUnder(const Eigen::Vector3f& p) const;
  /// Whether the other date's surface lies over p in its vertical cylinder of half a surface distance,
  /// and p's own date has nothing over p there (see the definition).
  bool underCover(const Eigen::Vector3f& p) const;
  /// Whether the other date's nearest point to p lies on level ground that p stands above.
  bool bareGroundNearest(const Eigen::Vector3f& p) const;
  bool outlier(const Eigen::Vector3f& p) const;
  bool off(PointRule rule) const { return (s_.disabled & static_cast<unsigned>(rule)) != 0; }
  bool displacedAlongNormal(const Eigen::Vector3f& p, OwnSurface& mine) const;
  bool displacedAlongFacing(const Eigen::Vector3f& p, OwnSurface& mine) const;
  /// Whether the other date's surface lies across \p axis (unit), ahead of p or behind it within the
  /// displacement reach, where p's own date saw nothing (the first surface met on each side decides).
  /// With \p plane (p's own plane's normal, the walk running along that plane), where p's own date
  /// sees it on one side of that plane only. With \p runs_on (the walk along a level facing axis, the
  /// sensor's line of sight), p's own date's surface running on from p along the walk to where the other
  /// date's surface is met is no occluder: the face beside p's edge, seen along it.
  bool displacedAlong(const Eigen::Vector3f& p, const Eigen::Vector3f& axis, const Eigen::Vector3f* plane = nullptr,
                      bool runs_on = false) const;
  enum class Sight { Nothing, Covered, SeenThrough };
  Sight alongSight(const Eigen::Vector3f& p, const Eigen::Vector3f& sight) const;

  const PointColumns& own_;
  const PointColumns& other_;
  PointStepScales s_;
  int hole_steps_;    // surface distances along the plane that span the largest hole
  int hole_columns_;  // columns that span it
};

}  // namespace volchange::detail
