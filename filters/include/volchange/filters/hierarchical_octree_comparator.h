#pragma once
/// \file
/// Volumetric change between two survey dates on an OctoMap octree, coarse depth to fine depth.
///
/// \code
///   volchange::HierarchicalOctreeComparator comparator;
///   volchange::HierarchicalOctreeComparator::Options options;   // data-driven defaults
///   options.progress = volchange::terminalProgress();
///   comparator.setOptions(options);
///   comparator.setReferenceCloud(date1);                         // kept by reference
///   comparator.setTargetCloud(date2);
///   const auto summary = comparator.compute();
///   std::cout << summary.FullReport();
///   for (const volchange::ChangedVoxel& v : comparator.finestChangedVoxels()) ...;
///   comparator.referenceChanged();                               // one 0/1 per reference point
/// \endcode
///
/// The method, step by step (each step documents its rule beside the option that controls it):
///  1. The bounding cube of both clouds is the root (depth 0); points are quantised to the sub-voxels of
///     the finest depth, counted per date and inserted as one entry per occupied sub-voxel into a
///     ChangeOcTree (change_octree.h); inner nodes hold the sums.
///  2. Every occupied node at the coarse depth is scored; a node's children are examined at the next
///     depth only if the node was changed; down to the finest depth. The score of a node: its cube split
///     into N sub-voxels, the density vector of each date d = points / sub-voxel volume (the target's
///     counts scaled by the dates' density ratio, see Summary::density_ratio), D = sum (d2 - d1)^2.
///  3. Point level: a point of one date that lies in or next to a finest changed voxel is changed when
///     the other date has no point within the surface distance of it AND the other date shows that the
///     space is now free (missing data is not change, see Options::surface_distance and the free-space
///     rule below), or when the other date's points within one or two surface distances form a plane
///     that the point stands off by more than Options::plane_distance. A point whose own date fills a
///     volume around it rather than a surface (crowns, outlier clusters: PointColumns::kScatter) and that
///     has the other date within a finest voxel, unless those points are one plane it stands off (the
///     ground a removed solid stood on, by its foot and corners) or it is a body gone from level ground
///     (its own neighbourhood holds a surface's count of points and the other date's first surface under
///     it is level, or the other date's nearest point lies on level ground under it: a moved car, whose
///     faces and edges look as scattered as a crown), is moving clutter, not change; so is
///     one with no point of the other date within a finest voxel that sits in a hole of the other date's
///     clutter: the other date's nearest point within half of Options::max_hole_size is scattered too,
///     p's own date has a point by it, and the other date goes on beyond p (holes are metres wide
///     whatever the spacing, while the voxel shrinks with it).
///     Two rules of issue 16 on top: when p's column gives no free-space evidence, a plane of the other
///     date about parallel to p's own, along p's normal within Options::displacement_reach, where p's
///     own date saw nothing, is a displaced surface (a storey, a balcony, a bricked-up opening in front
///     of the facade the other date saw), the same walk along the axis p's date's surfaces face
///     most where that axis is level (a survey of a facade from the front looks along it), which needs
///     no plane of p's own (p by an edge: a balcony's rim, a window's reveal) and, running along p's
///     plane (a balcony's floor and sides), takes the other date's facade it ends on for displaced
///     where p's own date sees that facade on one side of p's plane only; and outliers are never change: a point with few points of its
///     own date within two surface distances (kIsolatedFraction of the median count), or off the plane
///     of its own date's shell from half a surface distance to two (a point or a cluster floating over
///     a surface), or in a knot off its own date's level surface (a few points filling a volume there,
///     nothing else of that date off the surface around them), or whose own date's points linked
///     kFloatingLinkSpacings spacings apart make a component
///     spanning less than Options::min_component_extent (floating apart from every surface: a lone point,
///     an outlier cluster beside a real change, which the voxel components would keep with it). A roof of
///     the other date over p is evidence only where it is new over p (p's own date does not hold the same
///     plane over it). PointRule and Options::disabled_rules switch the point-level rules off one by one
///     (bench_families --ablation measures what each adds).
///  4. The finest voxels holding changed points are grouped in 26-connected components; components of
///     fewer than min_component voxels, or spanning less than min_component_extent metres along every
///     axis, are dropped with their points.
///
/// Free-space evidence (step 3). Photogrammetric clouds have holes where a date saw nothing, so "date B
/// has no point near p" alone is not change: B's surface must be seen to have moved away from p. In the
/// column of p (the footprint of a sub-voxel of the finest depth; when B has fewer than kEvidencePoints
/// points in it, with the 8 columns around it):
///  - B has no point at p's height (within the surface distance): otherwise B's surface passes there and
///    p sits in a hole of it (a hole in a roof smaller than a column);
///  - and B has at least kEvidencePoints points on exactly one side of p, above or below: a demolished
///    roof reveals the slab under it (B below p), a revealed slab was under the old roof (B above p),
///    rubble covers ground that was seen (B below); a hole in a facade has B's facade above and below
///    it, a hole in a roof has nothing of B around it;
///  - B above p: B's first surface over p (the points of the vertical cylinder of the surface distance
///    about p, from the lowest one up two surface distances) is a roof (a plane less steep than 60
///    degrees) that hid p: evidence, however narrow (a new container over the ground). So is a wall that
///    hid p, when p lies on a plane of its own date that B's surface continues beyond the wall but not on
///    p's side (the ground a removed box stood on). Otherwise, as below;
///  - B below p, its first surface under p (the vertical cylinder of the surface distance) level: B's
///    view passed through p's place (a car gone from between parked ones), evidence. Otherwise;
///  - B below p (or above without a roof): B's surface does not go on around p on both sides within
///    Options::max_hole_size (along p's own plane when p is on one: a hole at the top of a wall is
///    bracketed by the wall on its left and right, a hole in the ground under a tree by the ground around
///    it; a demolished storey is not); and, B above, B's surface over p is not a wall going on up from p while p itself
///    lies on a wall (a hole at the foot of a facade, behind a tree).
/// The column is the line of sight of nadir surveys only. Where a date's cloud carries normals oriented
/// toward its sensor (Options::line_of_sight), its points that do not face up (walls, undersides: seen
/// from the side) are judged along their normals first: the other date's surface behind p, with nothing
/// of it crossing a 24-degree cone in front of p, is evidence (it saw through p's place); anything
/// crossing that cone hid p: missing data, never removal; with neither, only a plane of the other date
/// displaced along p's normal is evidence, not the column (the line of sight of views from above: seen
/// from the side, the other date's facade below a hole says nothing of whether its sensors saw p's place).
/// Points facing up (roofs, ground) keep the column's rules, whose revealed ground the volumes measure.

#include <volchange/common/point_cloud.h>
#include <volchange/common/progress.h>
#include <volchange/filters/changed_voxel.h>

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace volchange {

class ChangeOcTree;

class HierarchicalOctreeComparator {
 public:
  /// The point-level rules of step 3, for Options::disabled_rules (ablation studies: what each adds).
  enum class PointRule : unsigned {
    PlaneOffset = 1,     ///< changed when standing off the other date's nearby plane
    ColumnEvidence = 2,  ///< free-space evidence in the point's vertical column (roof over, surface below)
    WallHiding = 4,      ///< free-space evidence from a wall of the other date that hid the point
    MovingClutter = 8,   ///< scattered points (crowns, clusters) with the other date around are not change
    Outliers = 16,       ///< points alone or standing off their own date's surface are not change
    FacingDisplacement = 32,  ///< the displacement test along the level axis the date's surfaces face
    UnderCover = 64,     ///< changed when the other date's surface lies over the point's column and its own not
    SeenThrough = 128,   ///< a point over a level surface its own date saw all round under it is not change (kSeenThroughFacing)
    CrownCap = 256,      ///< off the other date's plane where both dates' surfaces are rough (a swaying crown) is not change; the alignment's mask switches it off
  };

  struct Options {
    /// First depth at which every occupied node is scored; clamped to the finest depth. 0 = automatic:
    /// kAutoCoarseLevels (2) depths above the finest, or one where the coarse node's sub-voxels would be
    /// wider than kAutoCoarseSubvoxel metres. Why two: at the automatic finest depth a leaf on a level
    /// surface holds n >= 16 points, and the smallest change the components keep, k = min_component
    /// leaves, stands out of a node L levels up while 4^L < n k^2 / 24 (Poisson), L = 2 for n = 16,
    /// k = 9. Why fewer where the sub-voxels are wide: a change that moves a surface within one sub-voxel
    /// of the coarse node (a building razed to the ground under it, a stockpile cut or grown, a car gone
    /// from the ground it stood on) moves points from the top of the sub-voxel to its bottom and barely
    /// changes the node's density vector, so the finer depths under it are never examined; a surface
    /// moved by h stays in one sub-voxel of edge e with probability 1 - h / e, never when e <= h. Two
    /// levels up the sub-voxels are two leaves: 13.8 m on sparse airborne LiDAR (leaf 6.9 m), 3.8 m on
    /// earthworks and on the yard at 1.9 m leaves. Not fewer than one: scored at the finest depth, nodes
    /// hold too few points for the coarse bar (tried, seeds 1-3: the no-change controls flagged up to
    /// 0.12% of their points against 0.06%, LiDAR precision 0.949 against 0.953). Where even one level
    /// up the sub-voxels are wider than max_coarse_subvoxel (a leaf of metres: sparse airborne LiDAR at
    /// a point a metre apart, 6.9-7.5 m leaves), a coarse node below the bar on its own sub-voxels is
    /// scored again on the tree's cells under it (the finest depth's sub-voxels, which hold the median
    /// count the finest depth was chosen for) and is changed when that score passes the same bar
    /// (kAutoThresholdFactor times its own null mean): a one-storey building razed or built, lower than
    /// the leaf, has its roof and the ground under it in one sub-voxel of the node but not of its
    /// cells. Only with the automatic threshold and coarse depth. Measured (bench_families, LiDAR seeds
    /// 1-3 and 11-40): F1 unchanged on 1-3, seed 14 (1.01 m spacing, two such buildings lost whole at
    /// the coarse depth) 0.745 -> 0.904; the cost, swaying crowns a 3.5 m cell sees and a 7 m one
    /// averages out (seed 15 precision -0.016); earthworks and the yard (1.9 m leaves) F1 +0.006-0.008 and
    /// +0.002 on seeds 1-3 (stockpiles cut or grown within a sub-voxel).
    /// Coarser = fewer nodes to score but a small change must stand out of a larger node; finer = the
    /// hierarchy does less, and more points are judged (one level on the 500k demolition pair, leaf
    /// 0.63 m: +27% changed finest voxels, +5% CPU, the same changed points; there two levels are kept).
    /// The paper's 7 (with depth 11) is had by setting both.
    int coarse_depth = 0;
    /// Widest sub-voxel the automatic coarse depth allows, m; 0 = kAutoCoarseSubvoxel (1.5 m), infinity =
    /// always kAutoCoarseLevels above the finest. A caller that seeks only large changes at coarse leaves
    /// (the cloud alignment's change mask) keeps the two levels its fits were measured with.
    double max_coarse_subvoxel = 0.0;
    /// Finest depth (root = bounding cube = 0, at most 15 minus the sub-voxel levels). 0 = automatic:
    /// the largest depth at which the occupied sub-voxels of each date hold a median of at least
    /// kAutoDepthMedianPoints points, so that a sub-voxel emptied by change differs from its Poisson
    /// count noise by two standard deviations. Finer = sharper voxels but noisier density vectors.
    int depth = 0;
    /// Finest voxel edge in metres; when > 0 it overrides depth (the cube grows to leaf_size * 2^depth).
    double leaf_size = 0.0;
    /// Sub-voxels per node in the density vectors: 1 (the node itself), 8 (2x2x2, its children) or 64
    /// (4x4x4, its grandchildren). More = more sensitive to a change of shape inside a node, but each
    /// sub-voxel holds fewer points (noisier) and the tree is built deeper (memory).
    int subvoxels = 8;
    /// Change threshold on the score D at the finest depth, 1/m^6; 0 = automatic. A fixed threshold is
    /// scaled to coarser depths by (finest edge / edge)^4, the scaling of a surface's Poisson count noise
    /// in D (counts grow with the area, e^2; the score divides by the squared volume, e^6). Automatic: a
    /// node of the coarse depth is changed when D exceeds kAutoThresholdFactor times its own expected D
    /// under "no change" (Poisson counts: E[D] = sum (n1 + r^2 n2) / v^2, r the density ratio), so that
    /// dense and sparse nodes are held to the same significance. A finer node, examined only because its
    /// parent changed, holds few points, and there the question is where in the parent the change lies:
    /// it is changed when D exceeds its null mean by kAutoRefineSigmas null standard deviations, both
    /// exact given each sub-voxel's total count (binomial split between the dates). A low bar keeps the
    /// sub-nodes that carry the change; the point level and the components clean up after it.
    /// DepthSummary::threshold reports the median over the examined nodes.
    double threshold = 0.0;
    /// Connected components (26-neighbourhood) of fewer finest voxels than this are dropped: isolated
    /// specks are outliers and noise. The default, 9, is the smallest count a speck smaller than a voxel
    /// cannot reach: it can straddle at most 8 voxels (a voxel corner). Larger = fewer false alarms, but
    /// small true changes go.
    int min_component = 9;
    /// Connected components whose voxels span less than this, in metres, along every axis are dropped
    /// too, however many voxels they hold: at a fine leaf (0.3 m on 0.04 m facade clouds) a patch of
    /// noise or a cluster of outliers under a metre across fills min_component voxels, which the count
    /// alone cannot tell from a change. Metres, not voxels, because what is too small to be a change
    /// does not shrink with the leaf. At a leaf over a third of it the count already demands it
    /// (min_component 9 voxels of 26-connected cubes span at least 3 leaves), so coarse leaves are not
    /// affected. The default, 1.5 m: keeps a 2 m object whatever the leaf that keeps its voxels; on the
    /// facade family, tuning seeds 1-3, the no-change controls flagged 0.00233 / 0.00080 / 0.00081 of
    /// their points without it, 0.00132 / 0 / 0 with it, recall unchanged (2 m cost seed 2 0.04 of recall:
    /// bricked-up openings). Larger = fewer false alarms, small true changes go; 0 = no extent test.
    double min_component_extent = 1.5;
    /// Distance in metres under which a point has a counterpart in the other date (noise, sampling and
    /// registration residual). 0 = automatic: kSurfaceDistanceFactor times the median distance from a
    /// sample of reference points to their nearest target point (dominated by stable surfaces).
    double surface_distance = 0.0;
    /// Distance in metres from the other date's local plane beyond which a point that does have
    /// neighbours of the other date within the surface distance is still changed (the lowest decimetres
    /// of a removed wall over the slab that stays, the ground at the foot of a new heap). Only where
    /// the other date's neighbourhood is a plane (PointColumns' planarity test): at edges, corners and
    /// in vegetation nearness alone decides. 0 = automatic: kPlaneDistanceFactor robust standard
    /// deviations (1.4826 x the median) of the distances from a sample of reference points to the
    /// target's local planes, capped at the surface distance: the noise of both dates and the
    /// registration residual, measured on the mostly stable data. When that median exceeds three times
    /// the dates' own noise (each date's points about its own planes), the scene mostly changed and the
    /// own noise stands for it (the registration residual assumed no larger; Summary::warnings says so). Smaller = finer changes found, more noise flagged.
    double plane_distance = 0.0;
    /// Widest hole in metres that a date's surface can have where the other date saw the surface: the
    /// other date's surface going on on both sides of a point within this distance (along the point's own
    /// plane, or at its height) makes the point a hole in it, not a change. Occlusion holes in UAV
    /// photogrammetry (under trees, behind vehicles, under eaves) are up to a few metres whatever the
    /// point spacing, so this is in metres, not voxels. Larger = wider holes bridged, but a removal
    /// narrower than this with the other date's surface going on, in the same plane, on both sides (a
    /// slice cut out of one wall) is taken for a hole. 0 disables the test.
    double max_hole_size = 4.0;
    /// How far in metres along a point's normal the other date's surface is looked for, when the
    /// vertical column of the point gave no free-space evidence: a surface of the other date there,
    /// where the point's own date saw nothing, has moved (a bricked-up opening, a storey or a balcony
    /// added, a car gone from the ground). Metres, like the changes it finds; 0 disables the test.
    double displacement_reach = 4.0;
    /// PointRule bits switched off: for ablation studies (bench_families --ablation), and CrownCap for
    /// the alignment's change mask (a crown is not change, nor stable ground to fit on); 0 = every
    /// rule on. The hole test, the displacement test and the component filter have their own options.
    unsigned disabled_rules = 0;
    /// Along what the free-space evidence of the point step looks ("did the other date see through where
    /// this point is"). Automatic: along the normal of each point not facing up (walls, undersides)
    /// where a date's cloud carries normals oriented toward its sensor (volchange densify writes each point's normal facing the camera that
    /// matched it; kOrientedShare of neighbouring normals point to one side), else the vertical, the line
    /// of sight of nadir surveys (airborne LiDAR, clouds without normals). Along the line of sight, what
    /// the other date holds in front of p hid p (not removal); its surface behind p, where p's own date
    /// saw none, is the other date seeing through p's place. Vertical or Normals force one.
    enum class LineOfSight { Automatic, Vertical, Normals };
    LineOfSight line_of_sight = LineOfSight::Automatic;
    /// Worker threads, 0 = hardware concurrency. Results are identical whatever the number.
    int threads = 0;
    ProgressCallback progress;

    bool IsValid(std::string* error) const;
  };

  static constexpr double kAutoDepthMedianPoints = 4.0;
  static constexpr int kAutoCoarseLevels = 2;
  /// Widest sub-voxel of the automatic coarse depth, m: 1.5 m, the smallest change the default
  /// min_component_extent keeps, so that a surface moved by that much always leaves its coarse sub-voxel
  /// (see Options::coarse_depth). A size of the changes sought, not of the data: the leaf, from the
  /// data, decides how many levels fit under it.
  static constexpr double kAutoCoarseSubvoxel = 1.5;
  static constexpr double kAutoThresholdFactor = 3.0;
  static constexpr double kAutoRefineSigmas = 0.5;
  static constexpr double kSurfaceDistanceFactor = 3.0;
  static constexpr double kPlaneDistanceFactor = 4.0;
  static constexpr std::size_t kEvidencePoints = 2;
  /// A point with fewer of its own date's points within two surface distances than this fraction of
  /// the median such count (measured on both dates) stands alone in free space: an outlier, or one of
  /// a cluster of them, is never change (a surface's edge holds half the median, a corner a quarter).
  static constexpr double kIsolatedFraction = 0.3;
  /// A changed point whose own date's points, linked when closer than this many of that date's spacings
  /// (from the median count above: a disc of two surface distances holding n points), make a component
  /// spanning less than Options::min_component_extent along every axis floats apart from every surface
  /// (a lone outlier, a cluster of them): it is neither removed nor added, whatever the other date holds.
  /// Tuning seeds 1-3, worst seed: yard outliers flagged 0.117 -> 0.101. Linking the changed points only
  /// (one surface distance apart, components under min_component_extent dropped) cut them to 0.04 and
  /// every control to 0, but lost up to 0.20 of the yard's recall and 0.075 of the facade's (fragments
  /// of real change, a bricked-up opening's 1.5 m): measured, not kept. Most flagged outlier clusters lie
  /// within three spacings of a surface, where this rule cannot part them from it.
  static constexpr double kFloatingLinkSpacings = 3.0;
  /// A changed point is change only where its own date holds a surface patch through it: among its own
  /// date's points within kSupportSpacings of that date's spacings, a plane through it holding
  /// kSupportShare of what a disc of that radius holds at that spacing (pi kSupportSpacings^2 points;
  /// a quarter: an edge's half disc, a fold's face) within kSupportNoises of the date's own noise. An
  /// outlier cluster by a surface (a blob a few decimetres across, 4-12 points) and a swaying crown
  /// (volumetric scatter) hold no such plane. Fewer points than that around it say nothing of a patch
  /// (sparse data: the isolated-point rule judges those). Such a point keeps its voxel in the components
  /// (a real change's component is not cut up by its rim) but is neither removed nor added.
  /// bench_families --no-anchors, worst seed, outliers flagged / F1, tuning seeds 1-3: yard 0.159 ->
  /// 0.128 / 0.814 -> 0.811, sparse LiDAR 0.083 -> 0.076 / 0.896 -> 0.891, earthworks 0.044 -> 0.040 /
  /// 0.924 -> 0.924, facade 0.013 -> 0.007 / 0.935 -> 0.934; precision up on every seed. Measured, not
  /// kept: a third of the disc, or the points cleared before the components (their voxels gone with
  /// them), cut more outliers (yard 0.082) but cost up to 0.03 of the facade's recall and 0.15 of the
  /// LiDAR's; judging the sparse points too cut the yard's to 0.108 but lost LiDAR recall (0.830 ->
  /// 0.819 on seed 2) and a core of Autzen's agreement with M3C2.
  static constexpr double kSupportSpacings = 3.0;
  static constexpr double kSupportShare = 0.25;
  static constexpr double kSupportNoises = 2.0;
  /// Seen through (issue 16): where a date's surfaces face up most (its facing axis within 45 degrees of
  /// the vertical, |z| over this: a nadir survey), a changed point of it that floats over a level plane of
  /// its own date, which that date saw all round under it (the first point on a plane down its column of
  /// one spacing, past at most detail::kSeenThroughSteps points on none; over it by more than the plane
  /// distance; a point of that plane a surface distance from its foot in each of 8 directions), stands in
  /// what its own date saw as free space: an outlier over the ground or a car's roof, a crown over the
  /// ground. Like the surface-patch rule, its points are neither removed nor added and keep their voxels.
  /// Not along a level facing axis (a facade seen from the front sees the ground under a balcony). Tuning
  /// seeds 1-3, bench_families --no-anchors: free outliers flagged yard 0.128 / 0.101 / 0.087 -> 0.119 /
  /// 0.062 / 0.072, sparse LiDAR 0.057 / 0.076 / 0.030 -> 0.038 / 0.055 / 0.018, earthworks 0.033 / 0.040 /
  /// 0.028 -> 0.029 / 0.027 / 0.023; F1 no lower on any seed, precision up on every seed. Measured, not
  /// kept: the plane fitted over the whole sphere about q (an outlier cluster over it makes it no plane:
  /// a tenth of the effect), 4 directions (a box's wall by its corner has the ground on 4 sides: yard
  /// recall -0.006), the first point under p only (steps 1: two thirds of the effect) or 6 (LiDAR recall
  /// -0.003 with the 4-direction test).
  static constexpr double kSeenThroughFacing = 0.70710678;

  struct DepthSummary {
    int depth = 0;
    double leaf_size = 0.0;        ///< node edge at this depth, m
    double threshold = 0.0;        ///< threshold on D at this depth (automatic: median over nodes), 1/m^6
    std::size_t nodes_occupied = 0;
    std::size_t nodes_examined = 0;
    std::size_t nodes_changed = 0;
    double seconds = 0.0;
  };

  struct Summary {
    std::size_t reference_points = 0;
    std::size_t target_points = 0;
    std::size_t reference_changed = 0;
    std::size_t target_changed = 0;
    int depth = 0;                  ///< finest depth used
    int coarse_depth = 0;           ///< coarse depth used
    int subvoxels = 0;
    double leaf_size = 0.0;         ///< finest voxel edge, m
    Eigen::Vector3d cube_min = Eigen::Vector3d::Zero();  ///< local frame
    double cube_size = 0.0;
    double density_ratio = 1.0;     ///< reference density / target density on space both dates hold
    double surface_distance = 0.0;
    /// Plane distance used: kPlaneDistanceFactor robust standard deviations (1.4826 x the median)
    /// of the stable spread, capped at the surface distance (see Options::plane_distance).
    double plane_distance = 0.0;  ///< m
    /// The spread behind the automatic plane distance (0 when it was given): median distance of the
    /// reference points to the target's planes, of each date's points to its own planes (the two
    /// combined in quadrature: the noise without the registration residual), and the one the plane
    /// distance was taken from (the cross median unless most of the scene changed, then the own).
    double cross_plane_median = 0.0, own_plane_median = 0.0, stable_plane_median = 0.0;
    /// Automatic choices that are doubtful on these data (one line each, in FullReport).
    std::vector<std::string> warnings;
    std::size_t tree_nodes = 0;
    std::size_t finest_changed_voxels = 0;
    std::size_t components_kept = 0;
    std::size_t components_dropped = 0;
    /// Points without a counterpart in the other date that were kept unchanged for lack of evidence
    /// that the other date saw the space free (holes, occlusions).
    std::size_t points_without_free_space_evidence = 0;
    /// What the free-space evidence looked along for the reference and the target points (Options::
    /// line_of_sight): "vertical" or "normals", with the reason.
    std::string reference_sight, target_sight;
    std::vector<DepthSummary> depths;
    double seconds = 0.0;

    std::string BriefReport() const;
    std::string FullReport() const;
  };

  HierarchicalOctreeComparator();
  ~HierarchicalOctreeComparator();
  HierarchicalOctreeComparator(const HierarchicalOctreeComparator&) = delete;
  HierarchicalOctreeComparator& operator=(const HierarchicalOctreeComparator&) = delete;

  /// Throws volchange::Error when the options are not valid.
  void setOptions(const Options& options);
  const Options& options() const { return options_; }
  /// Kept by reference until compute(). The target is compared in the reference's shift.
  void setReferenceCloud(const PointCloud& reference);
  void setTargetCloud(const PointCloud& target);

  /// Runs the comparison. Throws volchange::Error on empty or non-finite input, Cancelled when the
  /// progress callback asks to stop.
  Summary compute();

  /// The nodes found changed at \p depth (between coarse and finest depth; empty elsewhere).
  const ChangedVoxels& changedVoxels(int depth) const;
  /// The finest voxels holding changed points, after the connected-component filter: what the volume
  /// estimator takes.
  const ChangedVoxels& finestChangedVoxels() const { return finest_; }
  /// One 0/1 per point, in input order.
  const std::vector<std::uint8_t>& referenceChanged() const { return reference_changed_; }
  const std::vector<std::uint8_t>& targetChanged() const { return target_changed_; }
  /// Per point, the score D of the deepest examined node holding it (0 where none was examined).
  const std::vector<float>& referenceScores() const { return reference_scores_; }
  const std::vector<float>& targetScores() const { return target_scores_; }

  /// The octree of the last compute() (nullptr before).
  const ChangeOcTree* octree() const { return tree_.get(); }
  /// Saves the octree as an OctoMap .ot file (type "ChangeOcTree"; OctoMap coordinates = local
  /// coordinates - Summary::cube_min). Written atomically; throws FileError on failure.
  void writeOctoMap(const std::string& path) const;

 private:
  Options options_;
  const PointCloud* reference_ = nullptr;
  const PointCloud* target_ = nullptr;
  std::unique_ptr<ChangeOcTree> tree_;
  std::vector<ChangedVoxels> per_depth_;
  ChangedVoxels finest_;
  std::vector<std::uint8_t> reference_changed_, target_changed_;
  std::vector<float> reference_scores_, target_scores_;
};

}  // namespace volchange
