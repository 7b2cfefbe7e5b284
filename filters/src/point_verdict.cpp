#include "point_verdict.h"

#include "crown_cap.h"
#include "wall_under_roof.h"

#include <Eigen/Geometry>

#include <cmath>
#include <limits>

namespace volchange::detail {

namespace {
constexpr float kVertical = 0.5f;  // |normal z| under this: a wall (steeper than 60 degrees)
// The share of a shell that must lie on its trimmed plane for p to be an outlier standing off it: the
// members of p's own cluster in the shell are a few of its tens of points, while at the foot of a wall
// or by an edge the other face is a third to a half of them (see outlier()).
constexpr double kTrimmedShare = 0.9;
// The cone in front of a point along its line of sight (see alongSight): its probes' radius over their
// distance (a half-angle of 24 degrees), up to kSightConeLeaves. Strecha change cases at 512 px, every
// point along its normal: 0.5 flags 3.5% of the facade a new wall hides (fountain-P11), 0.7 none; 1.0
// finds 1.3% less of the wall (Herz-Jesus-P25). Wider = fewer removals found, never more.
constexpr float kSightCone = 0.7f;
// The cone's probes widen up to this many finest voxels, and the walk goes on as a cylinder: a probe
// visits the columns its sphere spans, and a cone over the scene made Herz-Jesus-P25's comparison 6.5
// times slower. 8 leaves changes no number of the Strecha cases above; 4 flags 7.4% of fountain-P11's
// hidden facade, 2 16.7%.
constexpr float kSightConeLeaves = 8.0f;
// A surface the cone meets crosses the line of sight when its normal is within 60 degrees of it.
constexpr float kAcrossSight = 0.5f;
// The points a cylinder under a point should hold of the other date's surface, on average, for its plane
// (see levelSurfaceUnder): with a Poisson count of mean 7.5, fewer than kMinPlanePoints one time in eight.
constexpr float kPlaneCylinderPoints = 1.5f * PointColumns::kMinPlanePoints;
}  // namespace

class PointVerdict::OwnSurface {
 public:
  OwnSurface(const PointColumns& own, const Eigen::Vector3f& p, float radius) : own_(own), p_(p), radius_(radius) {}
  const PointColumns::LocalSurface& get() {
    if (!fitted_) surface_ = own_.surfaceNear(p_, radius_), fitted_ = true;
    return surface_;
  }

 private:
  const PointColumns& own_;
  const Eigen::Vector3f& p_;
  float radius_;
  bool fitted_ = false;
  PointColumns::LocalSurface surface_;
};

// The other date's first surface over p within r and within 2r, each found on first use: the roof
// test and the wall test both look at them.
class PointVerdict::CoverAbove {
 public:
  CoverAbove(const PointColumns& other, const Eigen::Vector3f& p, float r) : other_(other), p_(p), r_(r) {}
  /// Within \p radii (1 or 2) surface distances.
  const PointColumns::LocalSurface& within(int radii) {
    const std::size_t i = radii == 1 ? 0 : 1;
    if (!found_[i]) cover_[i] = other_.firstSurfaceAbove(p_, static_cast<float>(radii) * r_), found_[i] = true;
    return cover_[i];
  }

 private:
  const PointColumns& other_;
  const Eigen::Vector3f& p_;
  float r_;
  bool found_[2] = {false, false};
  PointColumns::LocalSurface cover_[2];
};

PointVerdict::PointVerdict(const PointColumns& own, const PointColumns& other, const PointStepScales& scales)
    : own_(own),
      other_(other),
      s_(scales),
      hole_steps_(static_cast<int>(std::ceil(scales.max_hole_size / scales.surface_distance))),
      hole_columns_(static_cast<int>(std::ceil(scales.max_hole_size / scales.column_size))) {}

PointVerdict::Result PointVerdict::judge(const Eigen::Vector3f& p, const Eigen::Vector3f* seen_from) const {
  const float r = s_.surface_distance;
  // A surface facing up is seen from above, where the vertical is its line of sight and the column's
  // rules hold (a nadir survey's roofs and ground, whose revealed ground the volumes measure: volchange
  // run's rendered survey lost half its removed volume with every point along its normal). A wall or
  // an underside is seen from the side or below: along its line of sight.
  const Eigen::Vector3f* sight = seen_from && seen_from->z() < kVertical ? seen_from : nullptr;
  OwnSurface mine(own_, p, 2 * r);
  CoverAbove cover(other_, p, r);
  // Along a line of sight, a wall of the other date that hid p hides it: p is covered there, not gone.
  const auto wallHid = [&] { return !sight && hiddenBehindWall(p, mine, cover); };
  // p stands off a plane of the other date by more than the plane distance; along a line of sight, on
  // the sensor's side of it only: behind it, that plane hid p (the Strecha facade behind a new wall, by
  // the facade's parts both dates saw: 2.35% of it flagged, none on its sensor's side only).
  const auto sensorSide = [&](const PointColumns::LocalSurface& plane) {
    return !sight || plane.distance * plane.normal.dot(*sight) > 0.0f;
  };
  const auto standsOff = [&](const PointColumns::LocalSurface& plane) {
    return !off(PointRule::PlaneOffset) && plane.planar && std::abs(plane.distance) > s_.plane_distance && sensorSide(plane);
  };
  const auto verdict = [&] {
    // A counterpart closer than the plane distance: p is on the other date's surface (and the plane
    // fits below, the costly part, are skipped for most stable points).
    if (other_.hasPointWithin(p, s_.plane_distance)) return Verdict::Unchanged;
    // Seen from above, p lies under the other date's surface: inside what the other date's solid was.
    if (!sight && underCover(p)) return Verdict::Changed;
    // The other date's surface passes within the surface distance: p is changed when that surface is a
    // plane and p stands off it (the foot of a removed wall over the slab left) and off its plane over two
    // surface distances too, where that is one (a plane through the few points of one surface distance
    // tilts with their noise: a ground point three deviations low, off its six neighbours' plane tilted
    // by 12 degrees, lies within the plane distance of the wider one), or when it is the foot
    // of a wall that hid p (the ground a removed box stood on, by the box's old wall); else nearness
    // keeps p, and always when a point of it lies within half the surface distance. Fewer points than
    // make a plane are no surface: the plane farther out decides (a facade's foot over sparse ground,
    // where the sphere cuts a small disc of it), unless the other date's column of p has a point at
    // p's height (its sparse surface passes there).
    // (None passes there when the plane distance reaches the surface distance, as on clouds denser than
    // their noise: the search is skipped.)
    if (s_.plane_distance < r) {
      const auto near = other_.surfaceNear(p, r);
      if (near.planar) {
        if (std::abs(near.distance) <= s_.plane_distance) return Verdict::Unchanged;
        const auto wide = other_.surfaceNear(p, 2 * r);
        if (off(PointRule::PlaneOffset)) return Verdict::Unchanged;
        if (!sensorSide(near)) return Verdict::NoEvidence;
        if (!off(PointRule::CrownCap) && roughOnBothDates(near, own_.surfaceNear(p, r), s_.plane_distance))
          return Verdict::Unchanged;
        return wide.planar && std::abs(wide.distance) <= s_.plane_distance ? Verdict::Unchanged : Verdict::Changed;
      }
      if (near.points >= PointColumns::kMinPlanePoints)  // the cheapest test first
        return wallMayHide(p) && !other_.hasPointWithin(p, 0.5f * r) && wallHid()
                   ? Verdict::Changed
                   : Verdict::Unchanged;
      if (near.points > 0) {
        if (other_.hasPointWithin(p, 0.5f * r)) return Verdict::Unchanged;
        if (wallMayHide(p) && wallHid()) return Verdict::Changed;
        if (levelInColumn(p, s_.plane_distance)) return Verdict::Unchanged;
        const auto wide = other_.surfaceNear(p, 2 * r);
        return standsOff(wide) ? Verdict::Changed : Verdict::Unchanged;
      }
    }
    // The same a little farther out: a plane of the other date that p stands off by more than the plane
    // distance (a slab revealed beside the old facade, the ground beside a new container).
    const auto wide = other_.surfaceNear(p, 2 * r);
    if (standsOff(wide)) return Verdict::Changed;
    // Along a line of sight: the other date's anything in front of p hid it, its surface behind p saw
    // through; with neither, a plane of the other date displaced along p's normal still is evidence, and
    // the column is not: it is the line of sight of views from above only. Seen from the side, the other
    // date's surface on one side of p in its column (the facade below a hole, the ground) says nothing of
    // whether its sensors saw p's place: the facade a wall painted into fountain-P11's odd images hides,
    // 2 m behind it and seen 35-70 degrees off its normal by the views the wall blocks (beyond the cone in
    // front), in a hole wider than the largest, was 18.3% flagged by the column (the rest 3.9%); without
    // it 3.9% (the rest 1.1%), the wall found on 97.5% of its points against 98.4%.
    if (sight) switch (alongSight(p, *sight)) {
        case Sight::Covered: return Verdict::NoEvidence;
        case Sight::SeenThrough: return Verdict::Changed;
        case Sight::Nothing: break;
      }
    return (!sight && surfaceMoved(p, mine, cover)) || displacedAlongNormal(p, mine) || displacedAlongFacing(p, mine)
               ? Verdict::Changed
               : Verdict::NoEvidence;
  }();
  if (verdict != Verdict::Changed) return {verdict, false};
  if (!off(PointRule::Outliers) && s_.isolated_below > 0 && outlier(p)) return {verdict, false};
  return {verdict, off(PointRule::MovingClutter) || !movingClutter(p, mine)};
}

// Outliers are never change: a point alone in free space (few points of its own date within two surface
// distances), or one standing off the plane its own date's points around it make (an isolated point or
// a small cluster floating over a surface): the shell from half a surface distance to two leaves out
// the cluster's own points, which lie within a few decimetres of each other. A point of a surface lies
// on the plane of its shell, or its shell is no plane (an edge, a corner, a wall's foot); off it by
// more than 0.35 surface distances as well as the plane distance, since a curved surface (a bump of
// sparse terrain, a heap's crest) bends away from its shell's plane by a fraction of the shell's radius
// (Autzen: 0.25 loses two cores of agreement with M3C2, 0.5 costs the sparse LiDAR family 0.1 of
// precision on seeds 4 and 6). The members of p's own cluster that fall in the shell (a cluster of
// 4-12 points is 0.3-0.5 m across, the shell's inner radius half a surface distance) tilt its plane or
// make it no plane at all: where the shell is no plane, its plane is fitted again on its points within
// the same distance of it, and p is an outlier when that plane holds kTrimmedShare of the shell and p
// stands off it. At the foot of a wall or by an edge the other face is too large a share of the shell
// for that. Tuning seeds 1-3 of the families: free outliers flagged 0.125-0.137 -> 0.103-0.127 (yard),
// 0.010-0.023 -> 0.006-0.016 (facade), 0.036-0.049 -> 0.030-0.038 (earthworks), the demolition series
// no worse. Shares of 0.75 and 0.85 cut more (yard 0.075-0.116) but cost the demolition series up to
// 0.0006 of F1 and Autzen a core of agreement with M3C2 (its real changed points by sparse edges).
bool PointVerdict::outlier(const Eigen::Vector3f& p) const {
  const float r = s_.surface_distance;
  const float off_by = std::max(s_.plane_distance, 0.3f * r);
  const auto shell = own_.surfaceAround(p, 0.5f * r, 2 * r);
  const auto floating = [&] {
    if (shell.points < s_.isolated_below) return true;
    if (shell.planar) return std::abs(shell.distance) > off_by;
    const auto kept = own_.surfaceAroundTrimmed(p, 0.5f * r, 2 * r, off_by);
    return kept.planar && static_cast<double>(kept.points) >= kTrimmedShare * static_cast<double>(shell.points) &&
           std::abs(kept.distance) > off_by;
  };
  return floating() && !onSparseWall(p);
}

// Seen from above (the date's surfaces facing up), a wall is sampled a tenth as densely as the roofs or
// less, and its points stand as alone as outliers do: a point under a roof of its own date that the other
// date lacks (see underRoofOfOneDate) is on the wall of a building razed or built, unless it is a knot
// denser than the surface there (an outlier cluster by the wall; a surface holds a sixteenth of the 2r
// disc's points within r/2). The comparator keeps such points from the floating and the surface-patch
// tests too (their points lie farther apart than those link, and the roof's plane does not pass through
// them). bench_families --no-anchors, seeds 1-3, sparse LiDAR F1 0.9329 / 0.9199 / 0.9091 -> 0.9407 /
// 0.9321 / 0.9275 with the outlier test alone, 0.9538 / 0.9479 / 0.9400 with all three, precision up on
// each seed; razed buildings' wall points lost 389 -> 252 -> 43 (seed 2, detection_breakdown); free
// outliers flagged 0.057 / 0.076 / 0.030 -> 0.060 / 0.083 / 0.033 (with the roof over p by more than
// the radius, see underRoofOfOneDate: F1 0.9506 / 0.9474 / 0.9380 with the crown test, earthworks
// unchanged). Without the facing test the facade
// family's F1 0.9601 -> 0.9588 (seed 2: its outliers under balconies); without the knot test LiDAR
// precision 0.9821 -> 0.9756 and outliers 0.032 -> 0.058 (seed 3, the outlier test alone); without the
// other date's roof lacking, earthworks precision 0.9892 -> 0.9889 (a stockpile's sparse flank under
// its top, both dates) and LiDAR 0.9821 -> 0.9779 (standing buildings' walls).
bool PointVerdict::onSparseWall(const Eigen::Vector3f& p) const {
  if (std::abs(s_.facing_axis.z()) < kVertical) return false;
  const float r = s_.surface_distance;
  // The roof first: most changed points have none of their own date over them (a query of the columns).
  return underRoofOfOneDate(own_, other_, p, r, std::max(s_.plane_distance, 0.3f * r)) &&
         own_.surfaceNear(p, 0.5f * r).points * 16 <= s_.surface_points + 16;
}

// The other date's surface has moved along p's normal, in front of p or behind it, to where p's own
// date saw nothing: a wall built in front of a facade, an opening bricked up, a storey or a balcony
// added. The column test (surfaceMoved) asks the same question along the vertical only, where a nadir
// view looks; this one asks it along p's normal, whatever the surface's orientation, of a plane of the
// other date parallel to p's (a displaced surface, not the edge or the clutter of something else). What both dates see in front of p (a tree, a balcony, a parked car that
// did not move) is no displaced surface: that is where holes come from.
bool PointVerdict::displacedAlongNormal(const Eigen::Vector3f& p, OwnSurface& mine) const {
  if (s_.displacement_reach <= 0.0f) return false;
  const auto& own = mine.get();
  return own.planar && displacedAlong(p, own.normal);
}

// The same along the axis p's date's surfaces face most (PointStepScales::facing_axis), where that axis
// is level: a survey of a facade from the front, whose sensor looks along it. Where the axis is vertical
// (a nadir survey) the column rules already look along it. Two kinds of new surface are missed by the
// walk along p's own normal: p by an edge of its own surface, whose neighbourhood over two surface
// distances is no plane (a balcony's front by its rim, a window's back by its reveal, a roof by its
// edge); and a surface along the line of sight (a balcony's floor, top and sides), which ends on the
// other date's facade, where p's own date sees that facade on one side of p's plane only (see
// displacedAlong). Facade family, seed 2 (detection_breakdown): building points lost 13,063 -> 12,055
// with the first kind, 7,833 with both (8,189 with the hole test below); seeds 1-3 (bench_families,
// worst seed) F1 0.9347 -> 0.9484, precision 0.9933 -> 0.9935; the other families and the demolition series are unchanged (their axis
// is the vertical).
bool PointVerdict::displacedAlongFacing(const Eigen::Vector3f& p, OwnSurface& mine) const {
  if (s_.displacement_reach <= 0.0f || off(PointRule::FacingDisplacement)) return false;
  if (s_.facing_axis.squaredNorm() == 0.0f || std::abs(s_.facing_axis.z()) >= kVertical) return false;
  const auto& own = mine.get();
  // The walk runs along p's plane when the axis lies within 30 degrees of it; there, the other date's
  // surface going on on both sides of p in p's plane makes p a hole of that date's (missing data): the
  // top of a balcony on both dates, unseen over a metre by one (tests/filters FacadeSurfaces: 0.815 of
  // those points flagged without this, 0.635 with it, as without the walk). It costs the facade family
  // 0.001-0.002 of F1 (seeds 1-3: 0.9587 / 0.9624 / 0.9502 -> 0.9575 / 0.9611 / 0.9484).
  const bool along = own.planar && std::abs(own.normal.dot(s_.facing_axis)) < 0.5f;
  if (along && s_.max_hole_size > 0.0 && bracketedAlongPlane(own, p)) return false;
  return displacedAlong(p, s_.facing_axis, along ? &own.normal : nullptr, true);
}

bool PointVerdict::displacedAlong(const Eigen::Vector3f& p, const Eigen::Vector3f& axis, const Eigen::Vector3f* plane,
                                  bool runs_on) const {
  const float r = s_.surface_distance;
  // Probes of 0.9 r every 1.5 r leave no gap along the walk: a surface across it is met.
  const int steps = std::min(64, std::max(1, static_cast<int>(std::ceil(s_.displacement_reach / (1.5f * r))) - 1));
  const float step = std::max(1.5f * r, s_.displacement_reach / static_cast<float>(steps + 1));
  const float probe = 0.9f * r;
  // Whether p's own date holds a point within r of every step of the walk from its start up to step i
  // (excluded): what it holds at step i is then p's own surface running on along the walk, not an
  // occluder in front of p.
  const auto runsOnTo = [&](const Eigen::Vector3f& start, const Eigen::Vector3f& n, int i) {
    for (int k = 0; k < i; ++k)
      if (!own_.hasPointWithin(start + n * (step * static_cast<float>(k)), r)) return false;
    return true;
  };
  for (const float sign : {1.0f, -1.0f}) {
    const Eigen::Vector3f n = sign * axis;
    const Eigen::Vector3f start = p + n * r;
    if (!other_.hasPointNearSteps(start, n, step, steps, probe)) continue;
    for (int i = 1; i <= steps; ++i) {
      const Eigen::Vector3f q = start + n * (step * static_cast<float>(i));
      if (!other_.hasPointWithin(q, probe)) continue;
      // Both dates see this surface: an occluder, not a displaced surface. Walking along p's own plane
      // (\p plane, its normal), the own date sees the other date's surface at q only on one side of
      // that plane where p's surface ends on it (a balcony's floor on the facade, whose other side the
      // other date saw): an occluder crosses p's plane, seen on both sides. The probes (0.45 r, 0.6 r off
      // the plane) reach within 0.15 r of it: where the noise reaches that far, p's surface's own points
      // fill both, and the walk stops as it would without a plane.
      // Without a plane (p by an edge of its surface: a balcony's front by its top, sides and floor, a
      // storey's side by its front), the own date's points at q are an occluder unless they run on from
      // p all along the walk (\p runs_on, the walk along the facing axis): the face beside p's edge, which
      // runs along the line of sight to the other date's facade it ends on, not something in front of p.
      // Facade family, seeds 1-3 (detection_breakdown): the balconies' points lost 5,569 -> 2,306 (3,819
      // of the 5,569 lay within 0.1 m of an edge), the openings' backs under a bricked-up infill 2,903 ->
      // 738, the old roof under the added storey 3,421 -> 1,754; F1 0.9561 / 0.9601 / 0.9476 -> 0.9702 /
      // 0.9722 / 0.9648, precision 0.9996 / 0.9990 / 0.9937 -> 0.9996 / 0.9989 / 0.9938. On the walk
      // along p's normal too (every family) it cost the yard's seed 3 precision 0.9705 -> 0.9697.
      const bool occluder = plane ? own_.hasPointWithin(q + *plane * (0.6f * r), 0.45f * r) &&
                                        own_.hasPointWithin(q - *plane * (0.6f * r), 0.45f * r)
                                  : own_.hasPointWithin(q, r) && !(runs_on && runsOnTo(start, n, i));
      if (occluder) break;
      // The displaced surface: a plane about across the walk (within 37 degrees), not stray points.
      const auto moved = other_.surfaceNear(q, 2 * r);
      return moved.points >= PointColumns::kMinPlanePoints && std::abs(moved.normal.dot(axis)) > 0.8f;
    }
  }
  return false;
}

// The free-space evidence along p's line of sight \p sight (toward the sensor that saw p), where the
// vertical is not it (a street-level or oblique image set): the other date holds a surface behind p
// (farther along the line of sight) and nothing in front of p: its sensor saw through p's place (a wall
// built in front of a facade, found on the wall). Anything of the other date in front of p hid p from it
// (the facade behind that wall, seen from the other date): missing data, not removal. Whether p's own
// date saw that surface behind p too says nothing: its views passed beside p, as the other date's views
// of the facade around a new wall do (asking it lost half of the wall in the Strecha cases). The walk
// behind p probes 0.9 surface distances every 1.5, so that no surface across the line is stepped over,
// from a surface distance off p (the other date's own surface at p was looked for before).
PointVerdict::Sight PointVerdict::alongSight(const Eigen::Vector3f& p, const Eigen::Vector3f& sight) const {
  if (s_.sight_reach <= 0.0f) return Sight::Nothing;
  const float r = s_.surface_distance;
  constexpr int kMaxSteps = 2048;  // a long walk takes longer steps, its probes widened alike
  const int steps = std::min(kMaxSteps, std::max(1, static_cast<int>(std::ceil(s_.sight_reach / (1.5f * r)))));
  const float step = std::max(1.5f * r, s_.sight_reach / static_cast<float>(steps));
  const float probe = 0.6f * step;
  // The cone about the line of sight in front of p: p's normal is not its ray. A surface the cone meets
  // hides p when it crosses the line of sight (the wall built in front of a facade), not when it runs
  // along it (the ground in front of a wall's foot, under a level line of sight).
  for (float d = 2.0f * r; d < s_.sight_reach;) {
    const float radius = std::max(0.9f * r, std::min(kSightCone * d, kSightConeLeaves * s_.leaf));
    const auto met = other_.nearestPoint(p + sight * (d + radius), radius);
    if (met.found) {
      const auto surface = other_.surfaceNear(met.point, 2 * r);
      if (!surface.planar || std::abs(surface.normal.dot(sight)) >= kAcrossSight) return Sight::Covered;
    }
    d += 2.0f * radius;
  }
  const Eigen::Vector3f back = -sight;
  const Eigen::Vector3f start = p + back * r;
  if (!other_.hasPointNearSteps(start, back, step, steps, probe)) return Sight::Nothing;
  for (int i = 1; i <= steps; ++i) {
    const Eigen::Vector3f q = start + back * (step * static_cast<float>(i));
    if (!other_.hasPointWithin(q, probe)) continue;
    // A surface, not a few stray points.
    return other_.surfaceNear(q, 2 * r).points >= PointColumns::kMinPlanePoints ? Sight::SeenThrough : Sight::Nothing;
  }
  return Sight::Nothing;
}

// The other date's surface moved away from p (rather than missing there): see the header.
bool PointVerdict::surfaceMoved(const Eigen::Vector3f& p, OwnSurface& mine, CoverAbove& cover) const {
  if (off(PointRule::ColumnEvidence)) return false;
  const float r = s_.surface_distance;
  const std::int32_t cx = other_.cellOf(p.x(), 0), cy = other_.cellOf(p.y(), 1);
  PointColumns::HeightCounts counts = other_.countByHeight(cx, cy, p.z(), r);
  // A column holding fewer points than the evidence needs says nothing either way (a surface's points
  // fall into columns by chance: with a few a column, one in twenty holds a single one).
  if (counts.total() < s_.evidence_points) {
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        if (dx != 0 || dy != 0) counts += other_.countByHeight(cx + dx, cy + dy, p.z(), r);
  }
  const bool above = counts.above >= s_.evidence_points, below = counts.below >= s_.evidence_points;
  // With nothing of the other date under p, what follows is evidence from above: the vertical must be
  // p's line of sight (see seenFromAbove).
  if (!below && !seenFromAbove(p)) return false;
  // Level points in p's column may be a wall's beside p, a column being wider than the surface distance.
  if (counts.level != 0) return above && !below && hiddenBehindWall(p, mine, cover);
  // A roof of the other date over p hid it (a new container or heap over the ground, the old roof
  // over a revealed slab), or a wall did: evidence however narrow the roof, so no bracket test.
  if (!below && (roofAbove(p, cover) || (above && hiddenBehindWall(p, mine, cover)))) return true;
  if (above == below) return false;
  // The wall test first: a few fits where the hole test makes up to four walks of hasPointWithin.
  if (above && wallGoesOnAbove(cover, mine.get())) return false;
  // The other date's first surface under p a level plane: its nadir view passed through p's place, which
  // no hole of its surface explains (a hole at a wall's top leaves that wall under p, a hole in a roof
  // nothing). The walk of the hole test would take the cars parked either side of a car gone from its
  // bay for the hole's rims (yard seed 1: 3,519 of the moved cars' points lost there).
  if (!above && levelSurfaceUnder(p)) return true;
  return s_.max_hole_size <= 0.0 || !bracketed(p, mine.get());
}

// A survey along a level axis (the date's facing axis, a facade seen from the front) sees a wall from the
// side and an underside from below: the vertical is the line of sight of a surface facing up only, whose
// own date holds nothing over it in its column (a roof's top, the top of a balcony). Elsewhere the other
// date's surface over p (a roof or a slab that p's own date saw as well) says nothing of whether the other
// date saw p's place, and a hole of the other date's under it reaching the surface's edge was taken for
// change: the facade family's controls (detection_breakdown --family facade --control, seeds 1-3) flagged
// 238 / 0 / 0 points, 236 of them on the building's underside (its bottom, 9 m under the roof), 0 now. On
// the change pairs F1 0.9702 / 0.9722 / 0.9648 -> 0.9700 / 0.9718 / 0.9672, precision 0.9996 / 0.9989 /
// 0.9938 -> 0.9996 / 0.9989 / 0.9994 (seed 3: 393 -> 35 false points); the other families, whose axis is
// the vertical, and the demolition series number for number the same. Column evidence off altogether on
// such dates (--disabled-rules 2) lost recall 0.9425 -> 0.9108 (seed 1: the storeys' and balconies' walls
// over the other date's level surfaces); counting the other date's points over such a p as none (so that
// those under it decided alone) flagged 589 / 570 on seeds 1 and 2 against 42 / 158, and 187 of seed 2's
// control.
bool PointVerdict::seenFromAbove(const Eigen::Vector3f& p) const {
  if (s_.facing_axis.squaredNorm() == 0.0f || std::abs(s_.facing_axis.z()) >= kVertical) return true;
  return own_.countByHeight(own_.cellOf(p.x(), 0), own_.cellOf(p.y(), 1), p.z(), s_.surface_distance).above == 0;
}

// p sits in a hole of the other date's surface when that surface goes on, on both sides of p, within
// the largest hole: along p's own plane where p is on one (a hole in a roof, in the ground under a
// tree, in a facade), else at p's height along x or along y.
bool PointVerdict::bracketed(const Eigen::Vector3f& p, const PointColumns::LocalSurface& mine) const {
  return mine.planar ? bracketedAlongPlane(mine, p) : bracketedAtHeight(p);
}

bool PointVerdict::bracketedAlongPlane(const PointColumns::LocalSurface& mine, const Eigen::Vector3f& p) const {
  const float r = s_.surface_distance;
  const Eigen::Vector3f& n = mine.normal;
  Eigen::Vector3f along = Eigen::Vector3f::UnitZ().cross(n);  // level, in the plane
  if (along.squaredNorm() < 0.1f) along = Eigen::Vector3f::UnitX() - n * n.x();  // a level plane
  along.normalize();
  const Eigen::Vector3f across = n.cross(along).normalized();
  const Eigen::Vector3f foot = p - n * mine.distance;  // p on its own plane
  // The other date's surface goes on where p's own date's surface, continuous from p, still runs: a hole
  // in one surface. Where p's own surface ends first (the roof of a car gone from its bay, beside the
  // roofs of the cars that stayed), what the other date has beyond is another surface, not a rim.
  const auto goesOn = [&](const Eigen::Vector3f& direction) {
    if (!other_.hasPointNearSteps(foot, direction, r, hole_steps_, r)) return false;
    for (int i = 1; i <= hole_steps_; ++i) {
      const Eigen::Vector3f q = foot + direction * (r * static_cast<float>(i));
      if (other_.hasPointWithin(q, r)) return true;
      if (!own_.hasPointWithin(q, r)) return false;
    }
    return false;
  };
  return (goesOn(along) && goesOn(-along)) || (goesOn(across) && goesOn(-across));
}

bool PointVerdict::bracketedAtHeight(const Eigen::Vector3f& p) const {
  const float r = s_.surface_distance;
  const std::int32_t cx = other_.cellOf(p.x(), 0), cy = other_.cellOf(p.y(), 1);
  const float lo = p.z() - r, hi = p.z() + r;
  // As along a plane: the other date's points at p's height where p's own date's run on from p.
  const auto side = [&](int sx, int sy) {
    if (!other_.anyInHeightRangeAlong(cx, cy, sx, sy, hole_columns_, lo, hi)) return false;
    for (int i = 0; i < hole_columns_; ++i) {
      const std::int32_t x = cx + sx * i, y = cy + sy * i;
      if (other_.anyInHeightRangeAlong(x, y, sx, sy, 1, lo, hi)) return true;
      if (!own_.anyInHeightRangeAlong(x, y, sx, sy, 1, lo, hi)) return false;
    }
    return false;
  };
  return (side(-1, 0) && side(1, 0)) || (side(0, -1) && side(0, 1));
}

// Whether the other date's column of p holds a point within \p band of p's height: its surface passes
// there (a point of a sparse surface). Two binary searches, where a fit over two surface distances
// visits tens of points in up to 25 columns.
bool PointVerdict::levelInColumn(const Eigen::Vector3f& p, float band) const {
  return other_.countByHeight(other_.cellOf(p.x(), 0), other_.cellOf(p.y(), 1), p.z(), band).level > 0;
}

// Whether the other date's column of p holds points above p and none below it: what a wall beside p
// that hid it leaves there (the wall or the roof it bore over p, no floor under p), and a cheap gate
// before the fits of hiddenBehindWall.
bool PointVerdict::wallMayHide(const Eigen::Vector3f& p) const {
  const auto counts = other_.countByHeight(other_.cellOf(p.x(), 0), other_.cellOf(p.y(), 1), p.z(), s_.surface_distance);
  return counts.above > 0 && counts.below == 0;
}

// A wall of the other date beside p hid p, as a roof over it would: p lies on a plane of its own date,
// the other date's first surface over p (within one or two surface distances) is a wall that p stands
// off, and the other date's surface in p's plane does not go on on p's side of that wall (a surface
// distance away from p) but does go on beyond it (a surface distance past the wall): the ground outside
// a removed box runs up to its wall, not under it. Where the other date saw the ground on p's side the
// point is near its surface; where it has a hole there by a building's wall, nothing goes on beyond the
// wall (the building's inside): missing data stays unchanged. The probes reach 0.9 surface distances,
// short of the wall's own points a surface distance away.
bool PointVerdict::hiddenBehindWall(const Eigen::Vector3f& p, OwnSurface& mine, CoverAbove& cover) const {
  if (off(PointRule::WallHiding)) return false;
  const float r = s_.surface_distance;
  const auto behind = [&](int radii) {
    const auto& wall = cover.within(radii);
    if (!wall.planar || std::abs(wall.normal.z()) >= kVertical || std::abs(wall.distance) <= s_.plane_distance) return false;
    // Level, across the wall (the own plane's fit, the costliest part, comes last).
    Eigen::Vector3f toward(wall.normal.x(), wall.normal.y(), 0.0f);
    toward.normalize();
    if (wall.distance > 0.0f) toward = -toward;
    const float reach = 0.9f * r;
    if (other_.hasPointWithin(p - toward * r, reach) ||
        !other_.hasPointWithin(p + toward * (std::abs(wall.distance) + r), reach))
      return false;
    const auto& own = mine.get();
    return own.planar && std::abs(own.normal.z()) >= kVertical;
  };
  return behind(1) || behind(2);
}

// A hole at the foot of a wall (occlusion by a tree, a texture-poor base) leaves the other date with its
// wall above p and nothing else: "the other date only above" then says nothing of free space when p
// sits on a wall and the other date's first surface above p is that same wall going on upwards. A
// roof over p (a revealed slab), or a wall over a point that is not on a wall, stay evidence.
// p's own neighbourhood need only face sideways, not be a plane: by a building's corner or at the
// wall's foot it bends onto the other wall or the ground, but its best plane stays the wall's. Both
// are looked at over two surface distances when one holds too few points for a plane: facades are
// sampled more sparsely than roofs (oblique views).
bool PointVerdict::wallGoesOnAbove(CoverAbove& cover, const PointColumns::LocalSurface& mine) const {
  const float r = s_.surface_distance;
  if (mine.points < PointColumns::kMinPlanePoints || std::abs(mine.normal.z()) >= kVertical) return false;
  const auto wallOver = [&](int radii) {
    const auto& c = cover.within(radii);
    return c.planar && std::abs(c.normal.z()) < kVertical && std::abs(c.distance) < r;
  };
  return wallOver(1) || wallOver(2);
}

// Whether p's own date lacks the other date's cover \p c over p (found within \p radii surface
// distances): its own first surface over p, in the same cylinder, the same plane (normals within 25
// degrees, offsets within the surface distance: fits of a few points tilt, and their offsets are taken
// at p, metres away) says the cover was there when p was seen. A plane, not a
// point near the cover: on sparse LiDAR a crown of p's own date a few metres from the cover's foot is
// no roof (Autzen: one core of agreement with M3C2 lost to the point test).
bool PointVerdict::newOver(const Eigen::Vector3f& p, const PointColumns::LocalSurface& c, int radii) const {
  const float radius = static_cast<float>(radii) * s_.surface_distance;
  const auto mine = own_.firstSurfaceAbove(p, radius);
  // Too few points over p for a plane: a point of p's own date by the cover's foot over p says it.
  if (mine.points < PointColumns::kMinPlanePoints) return !own_.hasPointWithin(p - c.normal * c.distance, radius);
  if (!mine.planar) return true;
  const float cosine = mine.normal.dot(c.normal);
  if (std::abs(cosine) < 0.9f) return true;
  return std::abs((cosine < 0.0f ? -mine.distance : mine.distance) - c.distance) > s_.surface_distance;
}

// p lies under the other date's surface, seen from above: the other date's points in the vertical
// cylinder of half a surface distance about p (two at least: one may be an outlier) all lie higher than p
// by more than the plane distance, and p's own date has nothing over p (within a surface distance, and in
// the cone of its line of sight above that, as alongSight's): the other date's view from above stopped
// on that surface where p's own date saw through to p, so p's place was inside the other date's solid
// (the ground a car, a container, a razed block or a heap stood on, or came to stand on). The nearness
// rules keep such points wherever the other date's ground beyond the solid's edge, or the solid's side,
// lies within a surface distance of p (an edge there, no plane), and the hole test takes that ground for
// a hole's rims. The cover must be one:
// - spread over no more height than the cylinder's width (no steeper than 45 degrees: a roof, a heap's
//   flank), or standing on a level plane at its foot that passes over p (a car's roof with its cabin's
//   wall beside p), not a wall beside p whose foot the other date did not see (an occlusion hole at a
//   wall's foot) or stands on p's own ground (p just outside a removed box, the other date's ground
//   missing from the narrow cylinder by chance);
// - over two surface distances, half a surface's worth of points (the median count within 2r: a roof
//   cut by its edge holds half), not a cluster of the other date's outliers floating over p; and no
//   wall (a plane steeper than 60 degrees): a few of a wall's noisy points can fall in the narrow
//   cylinder of a point a noise or two beyond it (the removed box of
//   HierarchicalOctreeComparator.FindsARemovedBoxAndNothingElse: the ground 0.13 m outside its wall).
// p's own date with nothing over it rules out the ground the other date did not see under a canopy, a
// crown or an underside both dates hold (the facade family's underside under a roof 9 m over it, on
// the date whose roof has a hole: its points within a surface distance are too few to tell).
// Measured with detection_breakdown on seed 2 of the families: truth-changed ground lost at the point
// rules 5,168 -> 4,449 (yard), 771 -> 397 (LiDAR), 2,057 -> 1,706 (earthworks). Of the yard's 5,168,
// 2,269 had nothing of the other date within 0.3 m of their vertical (a hole over the car: missing data);
// most of the rest lie within half a surface distance of the car's side. The facade family's ground (its
// wall, seen from the side) never reaches this rule. Each condition, measured against the others: without
// the level plane at the cover's foot, yard recall 0.8267 against 0.8294 and the test's scene 0.715
// against 0.807; without the height spread, yard precision 0.9732 against 0.9787 and its control 198
// points flagged against 164; without the half surface's worth, the earthworks control (seed 3) 95
// against 63 (the other date's outlier clusters over the ground); with p's own date looked for in the
// half-surface-distance cylinder only, the facade control (seed 1) 607 against 241 (the underside under
// a 9 m roof), within r but without the cone 254.
bool PointVerdict::underCover(const Eigen::Vector3f& p) const {
  if (off(PointRule::UnderCover)) return false;
  const float r = s_.surface_distance, radius = 0.5f * r;
  constexpr float kNoLimit = std::numeric_limits<float>::infinity();
  const float lowest = other_.lowestAbove(p, radius, -kNoLimit);
  if (!std::isfinite(lowest) || lowest <= p.z() + s_.plane_distance) return false;
  if (!std::isfinite(other_.lowestAbove(p, radius, lowest))) return false;  // a second point over p
  if (other_.highestBelow(p, radius, kNoLimit) - lowest > 2.0f * radius) {
    const auto foot = other_.surfaceInCylinder(p, r, lowest - s_.plane_distance, lowest + s_.plane_distance);
    if (!foot.planar || std::abs(foot.normal.z()) < kVertical || std::abs(foot.distance) <= s_.plane_distance) return false;
  }
  const auto cover = other_.surfaceInCylinder(p, 2 * r, lowest, lowest + 2 * r);
  if (cover.points < s_.surface_points / 2 || (cover.planar && std::abs(cover.normal.z()) < kVertical)) return false;
  if (std::isfinite(own_.lowestAbove(p, r, p.z() + s_.plane_distance))) return false;
  for (float d = 2.0f * r; d < s_.sight_reach;) {
    const float probe = std::max(0.9f * r, std::min(kSightCone * d, kSightConeLeaves * s_.leaf));
    const Eigen::Vector3f centre = p + Eigen::Vector3f::UnitZ() * (d + probe);
    // A probe whose lowest height is over the own date's highest point finds nothing, nor does any
    // above it: the walk up to the scene's reach made a fifth of a detection's work (the 500k pair).
    if (centre.z() - probe > own_.highest()) break;
    if (own_.hasPointWithin(centre, probe)) return false;
    d += 2.0f * probe;
  }
  return true;
}

// The cylinder is a surface distance wide, or wider where the other date is too sparse for that to hold
// kPlaneCylinderPoints of its surface on average (its median count within two surface distances over 4 *
// kPlaneCylinderPoints): at yard seed 3's density ratio of 1.86 the sparse date's ground under a car that
// arrived held fewer than the kMinPlanePoints a plane needs about half the time, and the hole test took
// the parked neighbours for a hole's rims (vehicle points lost at the point rules 2,283 -> 1,654). Tuning seeds
// 1-3: yard seed 3 F1 0.8356 -> 0.8536, small objects' recall 0.801 -> 0.842, precision 0.9685 ->
// 0.9696; LiDAR seed 2 and earthworks seed 1 +0.0001; the others and the demolition series number for
// number the same. Twice kMinPlanePoints instead widened the demolition series' cylinders (medians of
// 34-35) by 7% and lost 1-3 of every 10,000 of its changed points.
bool PointVerdict::levelSurfaceUnder(const Eigen::Vector3f& p) const {
  float radius = s_.surface_distance;
  if (s_.other_surface_points > 0 && static_cast<float>(s_.other_surface_points) < 4.0f * kPlaneCylinderPoints)
    radius = 2.0f * s_.surface_distance * std::sqrt(kPlaneCylinderPoints / static_cast<float>(s_.other_surface_points));
  const auto under = other_.firstSurfaceBelow(p, radius);
  return under.planar && std::abs(under.normal.z()) >= kVertical;
}

// Over the cylinder of two surface distances: a column can be too narrow to hold enough of the roof.
// Over one when two reach the other date's wall beside p (the floor by a removed box's wall, whose
// lowest points over p are the wall's, not the roof's).
// The roof hid p only if it is new over p: where p's own date holds that roof too (see newOver), p was
// seen with the roof there, so the vertical is not
// p's line of sight (an underside, the ground under a canopy) and the other date's missing p is a hole
// in it (the facade family's controls: 0.13% of their points, all on the building's underside, the
// other date's roof 9 m over them).
bool PointVerdict::roofAbove(const Eigen::Vector3f& p, CoverAbove& cover) const {
  const auto roof = [&](int radii) {
    const auto& c = cover.within(radii);
    return c.planar && std::abs(c.normal.z()) >= kVertical && newOver(p, c, radii);
  };
  return roof(1) || roof(2);  // the narrower fit first: the cheaper
}

// Clutter that moves and has holes (crowns in the wind, outlier clusters): p's own date fills a volume
// around p rather than a surface, and the other date holds points within a voxel of p that are not one
// plane p stands off. The foot and the corners of a removed solid look as scattered (two walls and the
// ground around p), but the other date holds there only the surface the solid stood on, or none; a
// swayed crown's other date there is the crown again, which is no plane.
// With none within a voxel, p may sit in a hole of the other date's crown: holes are metres wide
// whatever the spacing, and the voxel shrinks with it (0.64 m at 0.075 m spacing, where such points
// were 1604 of the 1835 false vegetation points, seed 1). p is then clutter when the other date's
// nearest point within half the largest hole (the hole's near rim) is scattered too and seen by p's
// own date as well (the crown both dates saw; an outlier cluster of the other date's is not), and the
// other date goes on beyond p (the far rim). A removed solid's nearest remains are a wall, the ground
// or a corner on one side of it only.
// The voxel is the reach because a crown sways by metres whatever the spacing. Measured against a reach
// of two surface distances (bench_families, worst seed; detection_breakdown, the demolition series' worst
// pair of seeds 1-3, today P 0.9879, F1 0.9741): yard F1 0.644 -> 0.687 (seeds 1-3), 0.714 -> 0.748
// (4-6), but demolition P 0.9797, F1 0.9701 (seed 1: 318 swayed crown points flagged, a crown's points
// within half a metre being a patch of one plane), earthworks P 0.9887 -> 0.9858, yard outliers flagged
// 0.117 -> 0.162. Two surface distances first and the voxel only where those hold none of the other
// date: yard 4-6 F1 0.729, demolition F1 0.9713 (121 crown points), yard control 0.00068 -> 0.00096.
// The voxel with the other date's nearest point scattered too: yard 4-6 F1 0.754, demolition P 0.9838.
bool PointVerdict::movingClutter(const Eigen::Vector3f& p, OwnSurface& mine) const {
  if (!mine.get().scattered()) return false;
  const auto around = other_.surfaceNear(p, s_.leaf);
  if (around.points == 0) {
    const float reach = static_cast<float>(0.5 * s_.max_hole_size);
    if (reach <= s_.leaf) return false;
    const auto rim = other_.nearestPoint(p, reach);
    if (!rim.found || !own_.hasPointWithin(rim.point, s_.surface_distance) ||
        !other_.surfaceNear(rim.point, 2 * s_.surface_distance).scattered())
      return false;
    // The far rim, beyond p from the near one: a crown curves away from the line through them, so
    // the probes are wide (a quarter of the largest hole, or a voxel).
    const int steps = static_cast<int>(std::ceil(s_.max_hole_size / s_.leaf));
    return other_.hasPointNearSteps(p, (p - rim.point).normalized(), s_.leaf, steps, std::max(s_.leaf, 0.5f * reach));
  }
  if (around.planar && std::abs(around.distance) > s_.plane_distance) return false;
  // A rigid body gone from the ground it stood on (a moved car: its faces and edges make its own
  // neighbourhood over two surface distances as scattered as a crown's), not a swayed crown: p's own
  // neighbourhood holds a surface's worth of points (a car's faces; a crown's leaves and an outlier
  // cluster are sparser) and the other date's first surface under p is level ground, or the other
  // date's nearest point lies on level ground under p (a crown's is the crown again, or a facade).
  // A surface's worth is the median over both dates, or p's own date's alone where that is lower: the
  // sparser date's faces hold fewer points at the same radius (yard seed 1, density ratio 0.54: the
  // moved cars' faces of its sparse date mostly held fewer points than the pooled median), while
  // the denser date keeps the pooled bar (its own: the cars of yard seed 1's dense date lost, 2,444 ->
  // 2,609 points; half its own: the demolition series' low crowns flagged, seed 1 P 0.9963 -> 0.9950).
  // Tuning seeds 1-3 (bench_families, detection_breakdown): yard F1 0.8330 / 0.8969 / 0.8321 ->
  // 0.8398 / 0.8975 / 0.8356, precision up on each, small objects' recall 0.791 -> 0.806 (worst
  // seed); the other families and the demolition series number for number the same.
  const std::size_t worth = std::min(s_.surface_points, s_.own_surface_points);
  if (worth > 0 && mine.get().points >= worth && levelSurfaceUnder(p)) return false;
  return !bareGroundNearest(p);
}

// The other date's nearest point to p (within a voxel) lies on a level plane, a surface's worth of points
// (isolated_below: a swayed crown's few points near p make a plane of five), that p stands above by more
// than the plane distance. The voxel neighbourhood (around, in movingClutter) holds the cars parked either
// side as well, which make it no plane.
// Measured on seeds 1-3 (bench_families, worst seed; the demolition series' worst pair of seeds 1-3 with
// detection_breakdown, before P 0.9879 / F1 0.9741): the level surface under p in the hole test alone,
// yard F1 0.644 -> 0.714; with this rule 0.779 (demolition P 0.9878); with the dense own neighbourhood over
// the level surface under p as well 0.814, small objects' recall 0.496 -> 0.799 (demolition 0.9878 /
// 0.9743). Not kept: the nearest point's plane in any direction flagged the crown beside A1's facade (the
// facade nearest: P 0.9874); its plane without the count, a crown's five points (P 0.9874); the level
// surface under p without the own date's count, outliers and crowns over the ground (yard outliers flagged
// 0.205, demolition P 0.9943 on seed 1's first pair against 0.9961); p's own neighbourhood over one surface
// distance not scattered (the finer scale of a car's faces) instead, the demolition series' crowns,
// sampled as sparse blobs (P 0.9823); the other date's nearest point scattered, as a crown's is, required
// (P 0.9836); the first surface under p over a cylinder of two surface distances as well (one holds
// about 8 points at the yard's 0.2 m spacing, too few for a plane under some cars' roofs): yard F1 0.821,
// MovedObjects 0.899 of the cars, but demolition P 0.9874 and yard outliers flagged 0.172 -> 0.184.
bool PointVerdict::bareGroundNearest(const Eigen::Vector3f& p) const {
  const auto nearest = other_.nearestPoint(p, s_.leaf);
  if (!nearest.found) return false;
  const auto ground = other_.surfaceNear(nearest.point, 2 * s_.surface_distance);
  if (!ground.planar || ground.points < s_.isolated_below || std::abs(ground.normal.z()) < kVertical) return false;
  const float above = (ground.distance + ground.normal.dot(p - nearest.point)) * (ground.normal.z() < 0.0f ? -1.0f : 1.0f);
  return above > s_.plane_distance;
}

}  // namespace volchange::detail
