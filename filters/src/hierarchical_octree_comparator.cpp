#include <volchange/filters/hierarchical_octree_comparator.h>

#include <volchange/common/atomic_file.h>
#include <volchange/common/error.h>
#include <volchange/filters/change_octree.h>

#include "floating_points.h"
#include "line_of_sight.h"
#include "median.h"
#include "morton_code.h"
#include <volchange/common/parallel_for.h>
#include "point_columns.h"
#include "point_verdict.h"
#include "radix_sort.h"
#include "sorted_voxel_codes.h"
#include "voxel_components.h"


#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <numeric>
#include <sstream>
#include <ostream>

namespace volchange {
using detail::Box;
using detail::Cell;
using detail::KeyedIndex;
using detail::kPointsPerChunk;
using detail::kMaxKeyDepth;

namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// Nodes per chunk of the per-depth loops: a coarse depth has a few thousand nodes, each standing for
/// hundreds of points, which chunks of thousands would leave to one thread.
constexpr std::size_t kNodesPerChunk = 128;
constexpr octomap::key_type kCubeKeyOffset = 32768;  // OctoMap's key of coordinate 0

int subvoxelLevels(int subvoxels) { return subvoxels == 64 ? 2 : subvoxels == 8 ? 1 : 0; }

/// Both clouds' points in the reference's local frame.
struct LocalPoints {
  const std::vector<Eigen::Vector3f>* reference = nullptr;
  const std::vector<Eigen::Vector3f>* target = nullptr;
  std::vector<Eigen::Vector3f> shifted_target;  // filled when the shifts differ
};

/// Levels below the cube down to which the tree is built on one thread; the subtrees under them (up to
/// 8^3, a few hundred occupied) are built in parallel.
constexpr unsigned kSplitDepth = 3;

/// The first OctoMap depth whose node differs between consecutive cells \p code and \p previous (codes
/// of the tree's leaf depth): the nodes from there down are new.
unsigned firstNewLevel(std::uint64_t code, std::uint64_t previous, unsigned tree_depth) {
  const unsigned digit = static_cast<unsigned>((63 - __builtin_clzll(code ^ previous)) / 3);
  return tree_depth - 1 - digit;
}

/// OctoMap's key of the leaf of Morton code \p code.
octomap::OcTreeKey octreeKey(std::uint64_t code) {
  const detail::VoxelKey k = detail::mortonDecode(code);
  return octomap::OcTreeKey(static_cast<octomap::key_type>(kCubeKeyOffset + k.x),
                            static_cast<octomap::key_type>(kCubeKeyOffset + k.y),
                            static_cast<octomap::key_type>(kCubeKeyOffset + k.z));
}

/// A node of our depth d with its Morton code at d.
struct NodeRef {
  ChangeOcTreeNode* node;
  std::uint64_t code;
};

ChangeNodeData sumCounts(ChangeOcTree& tree, ChangeOcTreeNode* node) {
  if (!tree.nodeHasChildren(node)) return node->getValue();
  ChangeNodeData total = node->getValue();
  total.reference_points = total.target_points = 0;
  for (unsigned i = 0; i < 8; ++i) {
    if (!tree.nodeChildExists(node, i)) continue;
    const ChangeNodeData c = sumCounts(tree, tree.getNodeChild(node, i));
    total.reference_points += c.reference_points;
    total.target_points += c.target_points;
  }
  node->setValue(total);
  return total;
}

void appendChildren(const ChangeOcTree& tree, const NodeRef& n, std::vector<NodeRef>& out) {
  if (!tree.nodeHasChildren(n.node)) return;
  for (unsigned i = 0; i < 8; ++i)
    if (tree.nodeChildExists(n.node, i)) out.push_back({const_cast<ChangeOcTreeNode*>(tree.getNodeChild(n.node, i)), n.code * 8 + i});
}

std::vector<NodeRef> nodesAtDepth(const ChangeOcTree& tree, const NodeRef& cube_root, int depth) {
  std::vector<NodeRef> level{cube_root};
  for (int d = 0; d < depth; ++d) {
    std::vector<NodeRef> next;
    for (const NodeRef& n : level) appendChildren(tree, n, next);
    level.swap(next);
  }
  return level;
}

/// Sub-voxel counts of a node, \p levels below it (absent descendants count zero).
void gatherSubvoxels(const ChangeOcTree& tree, const ChangeOcTreeNode* node, int levels,
                     std::vector<ChangeNodeData>& out) {
  if (levels == 0) {
    out.push_back(node->getValue());
    return;
  }
  for (unsigned i = 0; i < 8; ++i) {
    if (tree.nodeChildExists(node, i)) gatherSubvoxels(tree, tree.getNodeChild(node, i), levels - 1, out);
  }
}

struct NodeScore {
  double score = 0.0;     // D, 1/m^6
  double expected = 0.0;  // E[D] under no change, Poisson counts
  // E[D] and Var[D] under no change given each sub-voxel's total count: each of a sub-voxel's N points is
  // a target point with probability 1 / (1 + r), so its term ((1 + r) n2 - N)^2 has mean r N and variance
  // r N (1 + r)^2 + (2 N^2 - 6 N) r^2 (the binomial's second and fourth central moments).
  double conditional_expected = 0.0, conditional_variance = 0.0;
};

NodeScore scoreNode(const ChangeOcTree& tree, const ChangeOcTreeNode* node, int levels, double ratio,
                    double inverse_volume, std::vector<ChangeNodeData>& scratch) {
  scratch.clear();
  gatherSubvoxels(tree, node, levels, scratch);
  NodeScore s;
  for (const ChangeNodeData& c : scratch) {
    const double diff = ratio * c.target_points - static_cast<double>(c.reference_points);
    s.score += diff * diff;
    s.expected += c.reference_points + ratio * ratio * c.target_points;
    const double n = static_cast<double>(c.reference_points) + c.target_points;
    s.conditional_expected += ratio * n;
    s.conditional_variance += ratio * n * (1.0 + ratio) * (1.0 + ratio) + (2.0 * n * n - 6.0 * n) * ratio * ratio;
  }
  const double iv2 = inverse_volume * inverse_volume;
  s.score *= iv2;
  s.expected *= iv2;
  s.conditional_expected *= iv2;
  s.conditional_variance *= iv2 * iv2;
  return s;
}

constexpr double kMadToSigma = 1.4826;

/// |distance| from a sample of \p points (at most \p samples) to the local planes of \p columns within
/// \p radius, where they are planes.
std::vector<double> planeDistances(const std::vector<Eigen::Vector3f>& points, const detail::PointColumns& columns,
                                   float radius, std::size_t samples, int threads) {
  samples = std::min(samples, points.size());
  const std::size_t stride = points.size() / samples;
  std::vector<double> distances(samples, -1.0);
  parallelFor(samples, 1024, threads, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      const auto s = columns.surfaceNear(points[i * stride], radius);
      if (s.planar) distances[i] = std::abs(s.distance);
    }
  });
  distances.erase(std::remove(distances.begin(), distances.end(), -1.0), distances.end());
  return distances;
}

/// How far the dates' points stand off each other's planes on stable surfaces (the noise of both
/// dates plus the registration residual). The cross-date median is that spread when most of the
/// scene is stable. Each date's own points about its own planes measure the noise without the
/// residual: on the generated series (seeds 1-3, 0.25 and 0.3 m spacing) the cross median is 0.96 to
/// 1.89 times the own one, so a cross median beyond kMaxCrossToOwnNoise times it is not noise but a scene that mostly
/// changed (the real Autzen pair: 0.89 m against 0.14 m). There no part of the cross distances can be
/// told stable (a mixture whose stable share is small has no robust mode: the median of the distances
/// within the bound, tried on Autzen, is 0.29 m, most of the bound), so the own noise stands for the
/// spread: the registration residual is then assumed no larger than the noise, which the summary's
/// warning says.
struct PlaneSpread {
  double cross_median = 0.0, own_median = 0.0, stable_median = 0.0;
  bool measured = false;  // enough planar neighbourhoods; noiseless data measure a median of 0
  bool mostly_changed = false;
};
constexpr double kMaxCrossToOwnNoise = 3.0;
constexpr std::size_t kMinPlaneSamples = 100;

PlaneSpread planeSpread(const std::vector<Eigen::Vector3f>& ref_pts, const std::vector<Eigen::Vector3f>& tgt_pts,
                        const detail::PointColumns& ref_columns, const detail::PointColumns& tgt_columns, float radius,
                        int threads) {
  PlaneSpread spread;
  std::vector<double> cross = planeDistances(ref_pts, tgt_columns, radius, 20000, threads);
  if (cross.size() < kMinPlaneSamples) return spread;
  spread.measured = true;
  spread.cross_median = spread.stable_median = detail::median(std::move(cross));
  const std::vector<double> own_ref = planeDistances(ref_pts, ref_columns, radius, 5000, threads);
  const std::vector<double> own_tgt = planeDistances(tgt_pts, tgt_columns, radius, 5000, threads);
  if (own_ref.size() < kMinPlaneSamples || own_tgt.size() < kMinPlaneSamples) return spread;
  spread.own_median = std::hypot(detail::median(own_ref), detail::median(own_tgt));
  spread.mostly_changed = spread.cross_median > kMaxCrossToOwnNoise * spread.own_median;
  if (spread.mostly_changed) spread.stable_median = spread.own_median;
  return spread;
}

}  // namespace

bool HierarchicalOctreeComparator::Options::IsValid(std::string* error) const {
  const auto fail = [&](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (subvoxels != 1 && subvoxels != 8 && subvoxels != 64)
    return fail("subvoxels must be 1, 8 or 64 (got " + std::to_string(subvoxels) + ")");
  const int max_depth = kMaxKeyDepth - subvoxelLevels(subvoxels);
  if (depth < 0 || depth > max_depth)
    return fail("depth must be 0 (automatic) or 1.." + std::to_string(max_depth) + " with " +
                std::to_string(subvoxels) + " sub-voxels (got " + std::to_string(depth) + ")");
  if (coarse_depth < 0 || coarse_depth > max_depth)
    return fail("coarse_depth must be 0 (automatic) or 1.." + std::to_string(max_depth) + " (got " + std::to_string(coarse_depth) + ")");
  if (!(max_coarse_subvoxel >= 0.0))
    return fail("max_coarse_subvoxel must be >= 0 m (0 = automatic, infinity = two levels whatever the leaf)");
  if (!(leaf_size >= 0.0) || !std::isfinite(leaf_size)) return fail("leaf_size must be >= 0 (0 = from depth)");
  if (!(threshold >= 0.0) || !std::isfinite(threshold)) return fail("threshold must be >= 0 (0 = automatic)");
  if (!(surface_distance >= 0.0) || !std::isfinite(surface_distance))
    return fail("surface_distance must be >= 0 (0 = automatic)");
  if (!(plane_distance >= 0.0) || !std::isfinite(plane_distance))
    return fail("plane_distance must be >= 0 (0 = automatic)");
  if (min_component < 1) return fail("min_component must be >= 1 voxel");
  if (!(min_component_extent >= 0.0) || !std::isfinite(min_component_extent))
    return fail("min_component_extent must be >= 0 m (0 = no extent test)");
  if (!(max_hole_size >= 0.0) || !std::isfinite(max_hole_size)) return fail("max_hole_size must be >= 0 m (0 = no hole test)");
  if (!(displacement_reach >= 0.0) || !std::isfinite(displacement_reach))
    return fail("displacement_reach must be >= 0 m (0 = no displacement test)");
  if (threads < 0) return fail("threads must be >= 0 (0 = all cores)");
  return true;
}

HierarchicalOctreeComparator::HierarchicalOctreeComparator() = default;
HierarchicalOctreeComparator::~HierarchicalOctreeComparator() = default;

void HierarchicalOctreeComparator::setOptions(const Options& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error("HierarchicalOctreeComparator: " + why);
  options_ = options;
}

void HierarchicalOctreeComparator::setReferenceCloud(const PointCloud& reference) { reference_ = &reference; }
void HierarchicalOctreeComparator::setTargetCloud(const PointCloud& target) { target_ = &target; }

const ChangedVoxels& HierarchicalOctreeComparator::changedVoxels(int depth) const {
  static const ChangedVoxels kNone;
  return depth >= 0 && depth < static_cast<int>(per_depth_.size()) ? per_depth_[static_cast<std::size_t>(depth)] : kNone;
}

HierarchicalOctreeComparator::Summary HierarchicalOctreeComparator::compute() {
  const auto t_start = Clock::now();
  if (!reference_ || !target_) throw Error("HierarchicalOctreeComparator: set both clouds before compute()");
  if (reference_->empty()) throw Error("HierarchicalOctreeComparator: the reference cloud is empty");
  if (target_->empty()) throw Error("HierarchicalOctreeComparator: the target cloud is empty");
  const Options& opt = options_;
  const int threads = resolveThreads(opt.threads);
  const int levels = subvoxelLevels(opt.subvoxels);

  LocalPoints local;
  local.reference = &reference_->points;
  local.target = &target_->points;
  if (target_->shift != reference_->shift) {
    const Eigen::Vector3d delta = target_->shift - reference_->shift;
    local.shifted_target.resize(target_->size());
    for (std::size_t i = 0; i < target_->size(); ++i)
      local.shifted_target[i] = (target_->points[i].cast<double>() + delta).cast<float>();
    local.target = &local.shifted_target;
  }
  const auto& ref_pts = *local.reference;
  const auto& tgt_pts = *local.target;
  Box box = detail::finiteBox(ref_pts, "reference", threads);
  box.extend(detail::finiteBox(tgt_pts, "target", threads));

  Summary summary;
  summary.reference_points = ref_pts.size();
  summary.target_points = tgt_pts.size();
  summary.subvoxels = opt.subvoxels;

  // The cube.
  const Eigen::Vector3f lo = box.lo, hi = box.hi;
  const Eigen::Vector3d center = 0.5 * (lo.cast<double>() + hi.cast<double>());
  // A margin so that no point sits on the far faces, where float rounding could push it out.
  const double extent = std::max((hi - lo).cast<double>().maxCoeff() * (1.0 + 1e-4), 1e-3);
  int depth = opt.depth;
  double cube_size = extent;
  if (opt.leaf_size > 0.0) {
    depth = std::max(1, static_cast<int>(std::ceil(std::log2(extent / opt.leaf_size))));
    if (depth + levels > kMaxKeyDepth)
      throw Error("HierarchicalOctreeComparator: leaf_size " + std::to_string(opt.leaf_size) + " m needs depth " +
                  std::to_string(depth) + " over a " + std::to_string(extent) + " m site; at most " +
                  std::to_string(kMaxKeyDepth - levels) + " is possible: choose a larger leaf");
    cube_size = opt.leaf_size * std::ldexp(1.0, depth);
  }
  const Eigen::Vector3d cube_min = center - Eigen::Vector3d::Constant(0.5 * cube_size);
  summary.cube_min = cube_min;
  summary.cube_size = cube_size;
  reportProgress(opt.progress, "octree", 0.0);

  // Quantise and sort both dates (one thread each when there are two).
  std::vector<KeyedIndex> ref_sorted, tgt_sorted;
  {
    const int inner = std::max(1, threads / 2);
    if (threads >= 2) {
      std::thread worker([&] { tgt_sorted = detail::sortedCodes(tgt_pts, cube_min, cube_size, inner); });
      ref_sorted = detail::sortedCodes(ref_pts, cube_min, cube_size, inner);
      worker.join();
    } else {
      ref_sorted = detail::sortedCodes(ref_pts, cube_min, cube_size, 1);
      tgt_sorted = detail::sortedCodes(tgt_pts, cube_min, cube_size, 1);
    }
  }
  reportProgress(opt.progress, "octree", 0.3);

  if (depth == 0) {
    depth = 1;
    const std::size_t at_least = static_cast<std::size_t>(std::ceil(kAutoDepthMedianPoints));  // counts are integers
    for (int f = kMaxKeyDepth; f > levels; --f) {
      if (detail::medianVoxelCountAtLeast(ref_sorted, f, at_least, threads) &&
          detail::medianVoxelCountAtLeast(tgt_sorted, f, at_least, threads)) {
        depth = f - levels;
        break;
      }
    }
  }
  const int finest = depth + levels;  // the tree's leaf depth
  const double leaf = cube_size / std::ldexp(1.0, depth);
  // The automatic coarse depth: its sub-voxels, 2^(coarse_levels - levels) leaves, at most max_coarse_subvoxel.
  int coarse_levels = kAutoCoarseLevels;
  const double widest = opt.max_coarse_subvoxel > 0.0 ? opt.max_coarse_subvoxel : kAutoCoarseSubvoxel;
  while (coarse_levels > 1 && leaf * std::ldexp(1.0, coarse_levels - levels) > widest) --coarse_levels;
  const int coarse = opt.coarse_depth > 0 ? std::min(opt.coarse_depth, depth) : std::max(1, depth - coarse_levels);
  // Where even one level up the sub-voxels are wider than that, the coarse node is also scored on the
  // tree's own cells (its finest sub-voxels, which hold the median count the finest depth was chosen
  // for): see Options::max_coarse_subvoxel.
  const int coarse_split = finest - coarse;
  const bool split_finer = opt.coarse_depth == 0 && opt.threshold == 0.0 && coarse_split > levels &&
                           cube_size / std::ldexp(1.0, coarse + levels) > widest;
  summary.depth = depth;
  summary.coarse_depth = coarse;
  summary.leaf_size = leaf;

  // The tree: one entry per occupied sub-voxel, in Morton order so that consecutive entries share
  // their path down to where their codes first differ.
  const std::vector<Cell> cells = detail::mergeCells(ref_sorted, tgt_sorted, finest, threads);
  tree_ = std::make_unique<ChangeOcTree>(cube_size / std::ldexp(1.0, finest));
  ChangeOcTree& tree = *tree_;
  const unsigned tree_depth = tree.getTreeDepth();  // 16
  const unsigned root_level = tree_depth - static_cast<unsigned>(finest);
  // The levels down to kSplitDepth below the cube first, then the subtrees under them in parallel: each
  // holds a run of the cells and creates nodes only inside itself.
  const unsigned split = root_level + std::min(kSplitDepth, static_cast<unsigned>(finest));
  struct Subtree {
    ChangeOcTreeNode* root;
    std::size_t begin, end;  // its cells
  };
  std::vector<Subtree> subtrees;
  ChangeOcTreeNode* cube_node = nullptr;
  {
    std::array<ChangeOcTreeNode*, 17> path{};
    path[0] = tree.ensureRoot();
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const unsigned start = c == 0 ? 0 : firstNewLevel(cells[c].code, cells[c - 1].code, tree_depth);
      if (start >= split) continue;  // in the subtree of the cell before
      const octomap::OcTreeKey key = octreeKey(cells[c].code);
      for (unsigned t = start; t < split; ++t)
        path[t + 1] = tree.createNodeChild(path[t], octomap::computeChildIdx(key, static_cast<int>(tree_depth - 1 - t)));
      if (!subtrees.empty()) subtrees.back().end = c;
      subtrees.push_back({path[split], c, cells.size()});
    }
    cube_node = path[root_level];
  }
  std::vector<std::size_t> created(subtrees.size(), 0);
  parallelFor(subtrees.size(), 4, threads, [&](std::size_t b, std::size_t e) {
    std::array<ChangeOcTreeNode*, 17> path{};
    for (std::size_t s = b; s < e; ++s) {
      path[split] = subtrees[s].root;
      for (std::size_t c = subtrees[s].begin; c < subtrees[s].end; ++c) {
        const unsigned start = c == subtrees[s].begin ? split : firstNewLevel(cells[c].code, cells[c - 1].code, tree_depth);
        const octomap::OcTreeKey key = octreeKey(cells[c].code);
        for (unsigned t = start; t < tree_depth; ++t)
          path[t + 1] = path[t]->createUncountedChild(octomap::computeChildIdx(key, static_cast<int>(tree_depth - 1 - t)));
        created[s] += tree_depth - start;
        ChangeNodeData leaf_data;
        leaf_data.reference_points = cells[c].reference;
        leaf_data.target_points = cells[c].target;
        path[tree_depth]->setValue(leaf_data);
      }
    }
  });
  tree.countNodes(std::accumulate(created.begin(), created.end(), std::size_t{0}));
  sumCounts(tree, tree.getRoot());
  const NodeRef cube_root{cube_node, 0};
  summary.tree_nodes = tree.size();
  reportProgress(opt.progress, "octree", 1.0);

  // The dates' density ratio, on nodes both dates fill: a survey with half the points everywhere is
  // not a change. The median of the per-node ratios ignores the nodes that did change.
  {
    const int ratio_depth = std::clamp(depth - 3, 1, depth);
    std::vector<double> ratios;
    for (const NodeRef& n : nodesAtDepth(tree, cube_root, ratio_depth)) {
      const ChangeNodeData& v = n.node->getValue();
      if (std::min(v.reference_points, v.target_points) >= 20)
        ratios.push_back(static_cast<double>(v.reference_points) / v.target_points);
    }
    summary.density_ratio = ratios.size() >= 8 ? detail::median(ratios)
                                                : static_cast<double>(ref_pts.size()) / static_cast<double>(tgt_pts.size());
  }
  const double ratio = summary.density_ratio;

  // Coarse to fine.
  per_depth_.assign(static_cast<std::size_t>(depth) + 1, {});
  std::vector<std::vector<NodeRef>> examined(static_cast<std::size_t>(depth) + 1);
  examined[static_cast<std::size_t>(coarse)] = nodesAtDepth(tree, cube_root, coarse);
  std::vector<NodeRef> level_nodes = examined[static_cast<std::size_t>(coarse)];
  const double finest_edge = cube_size / std::ldexp(1.0, finest);
  const double finest_inverse_volume = 1.0 / (finest_edge * finest_edge * finest_edge);
  for (int d = coarse; d <= depth; ++d) {
    const auto t_depth = Clock::now();
    DepthSummary ds;
    ds.depth = d;
    ds.leaf_size = cube_size / std::ldexp(1.0, d);
    const double sub_edge = ds.leaf_size / std::ldexp(1.0, levels);
    const double inverse_volume = 1.0 / (sub_edge * sub_edge * sub_edge);
    ds.nodes_occupied = d == coarse ? level_nodes.size() : nodesAtDepth(tree, cube_root, d).size();
    std::vector<NodeRef>& nodes = examined[static_cast<std::size_t>(d)];
    if (d > coarse) nodes = level_nodes;
    ds.nodes_examined = nodes.size();

    // A fixed threshold follows the Poisson noise floor of a surface across depths. The automatic one
    // holds every node of the coarse depth to its own expected score under "no change" (dense and sparse
    // nodes to the same significance); below, a node is examined only because its parent changed, and
    // the question is where in the parent the change lies (see Options::threshold).
    const double fixed_threshold = opt.threshold > 0.0 ? opt.threshold * std::pow(leaf / ds.leaf_size, 4.0) : 0.0;
    std::vector<std::uint8_t> changed(nodes.size(), 0);
    std::vector<double> thresholds(nodes.size(), fixed_threshold);
    parallelFor(nodes.size(), kNodesPerChunk, threads, [&](std::size_t b, std::size_t e) {
      std::vector<ChangeNodeData> scratch;
      for (std::size_t i = b; i < e; ++i) {
        const NodeScore s = scoreNode(tree, nodes[i].node, levels, ratio, inverse_volume, scratch);
        if (fixed_threshold == 0.0)
          thresholds[i] = d == coarse ? kAutoThresholdFactor * s.expected
                                      : s.conditional_expected +
                                            kAutoRefineSigmas * std::sqrt(std::max(0.0, s.conditional_variance));
        ChangeNodeData v = nodes[i].node->getValue();
        v.score = static_cast<float>(s.score);
        changed[i] = s.score > thresholds[i];
        if (d == coarse && split_finer && !changed[i]) {
          const NodeScore f = scoreNode(tree, nodes[i].node, coarse_split, ratio, finest_inverse_volume, scratch);
          changed[i] = f.score > kAutoThresholdFactor * f.expected;
        }
        v.state = changed[i] ? ChangeNodeData::Changed : ChangeNodeData::Unchanged;
        nodes[i].node->setValue(v);
      }
    });
    ds.threshold = fixed_threshold > 0.0 ? fixed_threshold : detail::median(thresholds);
    std::vector<NodeRef> next;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      if (!changed[i]) continue;
      ++ds.nodes_changed;
      const ChangeNodeData& v = nodes[i].node->getValue();
      const detail::VoxelKey k = detail::mortonDecode(nodes[i].code);
      ChangedVoxel cv;
      cv.center = cube_min + (Eigen::Vector3d(k.x, k.y, k.z) + Eigen::Vector3d::Constant(0.5)) * ds.leaf_size;
      cv.size = ds.leaf_size;
      cv.score = v.score;
      cv.depth = static_cast<std::uint8_t>(d);
      cv.sign = ratio * v.target_points > v.reference_points ? 1 : -1;
      per_depth_[static_cast<std::size_t>(d)].push_back(cv);
      if (d < depth) appendChildren(tree, nodes[i], next);
    }
    level_nodes.swap(next);
    ds.seconds = secondsSince(t_depth);
    summary.depths.push_back(ds);
    reportProgress(opt.progress, "compare", static_cast<double>(d - coarse + 1) / (depth - coarse + 1));
  }

  // Per-point scores: the deepest examined node wins (depths are visited coarse to fine).
  reference_scores_.assign(ref_pts.size(), 0.0f);
  target_scores_.assign(tgt_pts.size(), 0.0f);
  for (int d = coarse; d <= depth; ++d) {
    const auto& nodes = examined[static_cast<std::size_t>(d)];
    parallelFor(nodes.size(), kNodesPerChunk, threads, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) {
        const float s = nodes[i].node->getValue().score;
        for (auto [sorted, scores] : {std::pair{&ref_sorted, &reference_scores_}, std::pair{&tgt_sorted, &target_scores_}}) {
          const auto [pb, pe] = detail::pointRange(*sorted, nodes[i].code, d);
          for (std::size_t j = pb; j < pe; ++j) (*scores)[(*sorted)[j].index] = s;
        }
      }
    });
  }

  // Point level: candidates in or next to the finest changed voxels.
  const std::int32_t cells_per_axis = 1 << depth;
  const auto& finest_changed = per_depth_[static_cast<std::size_t>(depth)];
  // 27 entries per voxel, filled in parallel; a neighbour outside the cube repeats the voxel's own code,
  // which the deduplication removes.
  constexpr std::size_t kBlock = 27;
  std::vector<std::uint64_t> candidates(finest_changed.size() * kBlock);
  parallelFor(finest_changed.size(), 256, threads, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      const Eigen::Vector3i k = ((finest_changed[i].center - cube_min) / leaf).array().floor().cast<int>();
      const std::uint64_t own = detail::mortonEncode(static_cast<std::uint32_t>(k.x()), static_cast<std::uint32_t>(k.y()),
                                                     static_cast<std::uint32_t>(k.z()));
      std::uint64_t* out = &candidates[i * kBlock];
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            const Eigen::Vector3i n = k + Eigen::Vector3i(dx, dy, dz);
            const bool inside = (n.array() >= 0).all() && (n.array() < cells_per_axis).all();
            *out++ = inside ? detail::mortonEncode(static_cast<std::uint32_t>(n.x()), static_cast<std::uint32_t>(n.y()),
                                                   static_cast<std::uint32_t>(n.z()))
                            : own;
          }
    }
  });
  detail::radixSortBy(candidates, 3 * depth, [](std::uint64_t code) { return code; });
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());

  // Columns are the sub-voxels' footprints: fine enough that a column's points describe one surface
  // piece, and still holding a few points of each date where a surface passes.
  const Eigen::Vector3f origin = cube_min.cast<float>();
  const float column_size = static_cast<float>(cube_size / std::ldexp(1.0, finest));
  const std::int32_t columns_per_axis = 1 << finest;
  reportProgress(opt.progress, "points", 0.0);
  std::unique_ptr<detail::PointColumns> ref_columns, tgt_columns;
  {
    std::thread worker;
    if (threads >= 2)
      worker = std::thread([&] { tgt_columns = std::make_unique<detail::PointColumns>(tgt_pts, origin, column_size, columns_per_axis); });
    ref_columns = std::make_unique<detail::PointColumns>(ref_pts, origin, column_size, columns_per_axis);
    if (worker.joinable()) worker.join();
    else tgt_columns = std::make_unique<detail::PointColumns>(tgt_pts, origin, column_size, columns_per_axis);
  }

  double surface_distance = opt.surface_distance;
  if (surface_distance <= 0.0) {
    const std::size_t samples = std::min<std::size_t>(ref_pts.size(), 20000);
    const std::size_t stride = ref_pts.size() / samples;
    std::vector<double> distances(samples);
    parallelFor(samples, 1024, threads, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) distances[i] = tgt_columns->nearestDistance(ref_pts[i * stride], float(leaf));
    });
    surface_distance = std::max(kSurfaceDistanceFactor * detail::median(std::move(distances)), 1e-6 * cube_size);
  }
  summary.surface_distance = surface_distance;
  const float r = static_cast<float>(surface_distance);
  double plane_distance = opt.plane_distance;
  if (plane_distance <= 0.0) {
    PlaneSpread spread = planeSpread(ref_pts, tgt_pts, *ref_columns, *tgt_columns, r, threads);
    // Dates sampled on one grid (generated clouds): the surface distance, from the nearest distances between
    // the dates, is then under the spacing and its neighbourhoods hold too few points to be planes. A
    // sub-voxel's column holds a few points of each date on a surface.
    if (!spread.measured && column_size > r)
      spread = planeSpread(ref_pts, tgt_pts, *ref_columns, *tgt_columns, column_size, threads);
    summary.cross_plane_median = spread.cross_median;
    summary.own_plane_median = spread.own_median;
    summary.stable_plane_median = spread.stable_median;
    // Floored at the surface distance's own floor: noiseless dates (a generated grid) measure 0, and a point
    // off a plane by float rounding is not change.
    plane_distance = spread.measured ? std::max(kPlaneDistanceFactor * kMadToSigma * spread.stable_median, 1e-6 * cube_size)
                                     : surface_distance;
    if (!spread.measured)
      summary.warnings.push_back("too few planar neighbourhoods to measure the noise: plane distance = surface distance");
    else if (spread.mostly_changed) {
      std::ostringstream w;
      w << std::setprecision(3) << "the dates stand off each other's planes by a median " << spread.cross_median
        << " m, " << spread.cross_median / spread.own_median << " times their own noise (" << spread.own_median
        << " m): most of the scene changed; the plane distance comes from the own noise, assuming a registration "
           "residual no larger: check it";
      summary.warnings.push_back(w.str());
    }
    // Dense clouds, spacing under the noise: the plane rule cannot reach past nearness; not doubtful, so no warning.
    plane_distance = std::min(plane_distance, surface_distance);
  }
  summary.plane_distance = plane_distance;
  const float plane_threshold = static_cast<float>(plane_distance);

  reference_changed_.assign(ref_pts.size(), 0);
  target_changed_.assign(tgt_pts.size(), 0);
  std::vector<std::uint64_t> without_evidence(candidates.size(), 0);
  struct DateView {
    const std::vector<KeyedIndex>* sorted;
    const std::vector<Eigen::Vector3f>* points;
    const std::vector<Eigen::Vector3f>* sight;  // empty: the vertical
    detail::PointVerdict verdict;
    std::vector<std::uint8_t>* changed;
    std::vector<std::uint8_t>* walls;  // changed points on a sparse wall (PointVerdict::onSparseWall)
  };
  detail::PointStepScales scales;
  scales.surface_distance = r;
  scales.plane_distance = plane_threshold;
  scales.leaf = static_cast<float>(leaf);
  scales.max_hole_size = opt.max_hole_size;
  scales.column_size = column_size;
  scales.evidence_points = kEvidencePoints;
  scales.displacement_reach = static_cast<float>(opt.displacement_reach);
  scales.disabled = opt.disabled_rules;
  // The line of sight (Options::line_of_sight): what hides a point lies anywhere up to its sensor, within
  // the scene.
  scales.sight_reach = static_cast<float>(cube_size);
  detail::SightFromNormals ref_sight, tgt_sight;
  if (opt.line_of_sight != Options::LineOfSight::Vertical) {
    const bool force = opt.line_of_sight == Options::LineOfSight::Normals;
    ref_sight = detail::sightFromNormals(*reference_, r, force);
    tgt_sight = detail::sightFromNormals(*target_, r, force);
  }
  summary.reference_sight = ref_sight.sight.empty() ? "vertical" : "normals";
  summary.target_sight = tgt_sight.sight.empty() ? "vertical" : "normals";
  if (!ref_sight.why.empty()) summary.reference_sight += " (" + ref_sight.why + ")";
  if (!tgt_sight.why.empty()) summary.target_sight += " (" + tgt_sight.why + ")";
  double spacing[2] = {0.0, 0.0};  // each date's point spacing, m
  std::size_t own_counts[2] = {0, 0};   // each date's median count alone (PointStepScales::own_surface_points)
  {
    // The median count of a point's own neighbours within two surface distances, over a sample of each
    // date: what a surface holds at this spacing and radius.
    // Each date's spacing from its own median: a surface's disc of radius 2r holding n points, spacing
    // 2r sqrt(pi / n).
    std::vector<double> counts;
    int d = 0;
    for (const auto& [pts, columns] : {std::pair{&ref_pts, ref_columns.get()}, std::pair{&tgt_pts, tgt_columns.get()}}) {
      const std::size_t samples = std::min<std::size_t>(pts->size(), 2000);
      const std::size_t stride = pts->size() / samples;
      // Each sample's own-date point count within \p radius.
      const auto countsWithin = [&](float radius) {
        std::vector<double> n(samples);
        parallelFor(samples, 256, threads, [&](std::size_t b, std::size_t e) {
          for (std::size_t i = b; i < e; ++i) n[i] = double(columns->surfaceNear((*pts)[i * stride], radius).points);
        });
        return n;
      };
      const std::vector<double> near = countsWithin(2 * r);
      counts.insert(counts.end(), near.begin(), near.end());
      own_counts[d] = static_cast<std::size_t>(detail::median(near));
      double radius = 2.0 * r;
      double own = detail::median(near);
      // A disc too small to hold a plane says nothing of the spacing: dates sampled on one grid have
      // nearest distances of 0, so their surface distance is its floor and the disc holds p alone
      // (spacing 1e-4 m on a 0.2 m grid: every point floated apart). Counted again over one leaf.
      if (own < static_cast<double>(detail::PointColumns::kMinPlanePoints) && leaf > radius) {
        radius = leaf;
        own = detail::median(countsWithin(static_cast<float>(leaf)));
      }
      spacing[d++] = radius * std::sqrt(EIGEN_PI / std::max(own, 1.0));
    }
    const double median_count = detail::median(std::move(counts));
    scales.surface_points = static_cast<std::size_t>(median_count);
    scales.isolated_below = static_cast<std::size_t>(kIsolatedFraction * median_count);
  }
  // Each date's facing axis (the displacement walk along it, PointVerdict::displacedAlongFacing).
  detail::PointStepScales ref_scales = scales, tgt_scales = scales;
  const auto facing = [&](const detail::PointColumns& columns, const std::vector<Eigen::Vector3f>& pts) {
    const detail::FacingAxis f = detail::facingAxis(columns, pts, 2 * r);
    return f.share > detail::kFacingShare ? f.axis : Eigen::Vector3f::Zero();
  };
  ref_scales.facing_axis = facing(*ref_columns, ref_pts);
  ref_scales.own_surface_points = own_counts[0];
  tgt_scales.own_surface_points = own_counts[1];
  ref_scales.other_surface_points = own_counts[1];
  tgt_scales.other_surface_points = own_counts[0];
  tgt_scales.facing_axis = facing(*tgt_columns, tgt_pts);
  std::vector<std::uint8_t> walls[2] = {std::vector<std::uint8_t>(ref_pts.size(), 0), std::vector<std::uint8_t>(tgt_pts.size(), 0)};
  const DateView dates[2] = {
      {&ref_sorted, &ref_pts, &ref_sight.sight, {*ref_columns, *tgt_columns, ref_scales}, &reference_changed_, &walls[0]},
      {&tgt_sorted, &tgt_pts, &tgt_sight.sight, {*tgt_columns, *ref_columns, tgt_scales}, &target_changed_, &walls[1]}};
  parallelFor(candidates.size(), 256, threads, [&](std::size_t b, std::size_t e) {
    for (std::size_t c = b; c < e; ++c) {
      for (const DateView& date : dates) {
        const auto [pb, pe] = detail::pointRange(*date.sorted, candidates[c], depth);
        for (std::size_t j = pb; j < pe; ++j) {
          const std::uint32_t idx = (*date.sorted)[j].index;
          const Eigen::Vector3f& p = (*date.points)[idx];
          const auto result = date.verdict.judge(p, date.sight->empty() ? nullptr : &(*date.sight)[idx]);
          if (result.verdict == detail::Verdict::NoEvidence) ++without_evidence[c];
          if (result.changed) (*date.changed)[idx] = 1;
          if (result.changed && date.verdict.onSparseWall(p)) (*date.walls)[idx] = 1;
        }
      }
    }
  });
  for (auto n : without_evidence) summary.points_without_free_space_evidence += n;
  // Outliers are never change: a changed point whose own date's points, linked kFloatingLinkSpacings of
  // that date's spacings apart, make a component spanning less than min_component_extent (a lone point,
  // a cluster floating off a surface) is neither removed nor added.
  // A sparse wall's points (PointVerdict::onSparseWall) lie farther apart than the link: they stay changed.
  // A changed point on no surface patch of its own date (kSupportSpacings, kSupportShare, kSupportNoises:
  // an outlier cluster by a surface, a crown's scatter) is neither removed nor added; its voxel stays
  // in the components. The tolerance is kSupportNoises of one date's own noise (the median off the own
  // planes, both dates' in quadrature: one date's is 1/sqrt 2 of it), or of the plane distance's
  // kPlaneDistanceFactor robust deviations when that was given; no plane is thinner than a tenth of
  // the spacing it is sampled at (noiseless generated grids, float rounding).
  // Each date's two rules read and write that date's points and flags only: the two dates run at once
  // (the floating rule and the patch rule's index are serial within a date).
  std::vector<std::uint8_t> unsupported[2];
  if (!(opt.disabled_rules & static_cast<unsigned>(PointRule::Outliers))) {
    const double own_sigma = summary.own_plane_median > 0.0 ? kMadToSigma * summary.own_plane_median / std::sqrt(2.0)
                                                            : plane_distance / kPlaneDistanceFactor;
    const auto min_support = static_cast<std::size_t>(std::ceil(kSupportShare * EIGEN_PI * kSupportSpacings * kSupportSpacings));
    const detail::PointColumns* own_columns[2] = {ref_columns.get(), tgt_columns.get()};
    const Eigen::Vector3f* facing[2] = {&ref_scales.facing_axis, &tgt_scales.facing_axis};
    parallelForEach(2, 1, threads, [&](std::size_t d) {
      detail::dropFloatingChanges(*dates[d].points, *dates[d].changed, static_cast<float>(kFloatingLinkSpacings * spacing[d]),
                                  static_cast<float>(opt.min_component_extent));
      for (std::size_t i = 0; i < walls[d].size(); ++i) (*dates[d].changed)[i] |= walls[d][i];
      const auto tolerance = static_cast<float>(std::max(kSupportNoises * own_sigma, 0.1 * spacing[d]));
      unsupported[d] = detail::unsupportedChanges(*dates[d].points, *dates[d].changed, static_cast<float>(kSupportSpacings * spacing[d]),
                                                  tolerance, min_support, threads);
      // Seen from above (the date's surfaces face up most: a nadir survey), a changed point over a level
      // surface its own date saw all round under it floats in what its own date saw as free space.
      if (!(opt.disabled_rules & static_cast<unsigned>(PointRule::SeenThrough)) && std::abs(facing[d]->z()) > kSeenThroughFacing) {
        const std::vector<std::uint8_t> seen = detail::seenThroughChanges(*own_columns[d], *dates[d].points, *dates[d].changed,
                                                                          static_cast<float>(spacing[d]), r, plane_threshold, tolerance, threads);
        for (std::size_t i = 0; i < seen.size(); ++i) unsupported[d][i] |= seen[i];
      }
      // A changed point in a knot off its own date's level surface (a blob filling a volume, nothing else
      // off that surface around it) is an outlier cluster over that surface; off it by what
      // PointVerdict::outlier asks (the plane distance, a curved surface's bend).
      const std::vector<std::uint8_t> knots = detail::knotsOffSurface(*own_columns[d], *dates[d].points, *dates[d].changed, r,
                                                                       std::max(plane_threshold, 0.3f * r), threads);
      for (std::size_t i = 0; i < knots.size(); ++i) unsupported[d][i] |= knots[i];
      // Neither is a sparse wall a surface patch (its points a few metres apart): its points stay changed.
      for (std::size_t i = 0; i < walls[d].size(); ++i) unsupported[d][i] &= static_cast<std::uint8_t>(!walls[d][i]);
    });
  }
  reportProgress(opt.progress, "points", 0.7);

  // The finest voxels holding changed points, then their connected components.
  // Each chunk of sorted points collects its changed points' voxels (sorted, so repeats are adjacent).
  std::vector<std::uint64_t> changed_codes;
  for (const DateView& date : dates) {
    const std::vector<KeyedIndex>& sorted = *date.sorted;
    std::vector<std::vector<std::uint64_t>> per_chunk((sorted.size() + kPointsPerChunk - 1) / kPointsPerChunk);
    parallelFor(sorted.size(), kPointsPerChunk, threads, [&](std::size_t b, std::size_t e) {
      std::vector<std::uint64_t>& codes = per_chunk[b / kPointsPerChunk];
      for (std::size_t i = b; i < e; ++i)
        if ((*date.changed)[sorted[i].index]) {
          const std::uint64_t code = detail::codeAtDepth(sorted[i].key, depth);
          if (codes.empty() || codes.back() != code) codes.push_back(code);
        }
    });
    for (const auto& codes : per_chunk) changed_codes.insert(changed_codes.end(), codes.begin(), codes.end());
  }
  detail::radixSortBy(changed_codes, 3 * depth, [](std::uint64_t code) { return code; });
  changed_codes.erase(std::unique(changed_codes.begin(), changed_codes.end()), changed_codes.end());
  const std::vector<std::uint32_t> component = detail::connectedComponents26(changed_codes);
  const std::uint32_t components = component.empty() ? 0 : *std::max_element(component.begin(), component.end()) + 1;
  std::vector<std::uint32_t> component_size(components, 0);
  for (auto id : component) ++component_size[id];
  {
    // Each component's span in voxels along its widest axis; one too narrow is dropped like one too small.
    std::vector<Eigen::Vector3i> lo(components, Eigen::Vector3i::Constant(cells_per_axis)), hi(components, Eigen::Vector3i::Constant(-1));
    for (std::size_t v = 0; v < changed_codes.size(); ++v) {
      const detail::VoxelKey k = detail::mortonDecode(changed_codes[v]);
      lo[component[v]] = lo[component[v]].cwiseMin(Eigen::Vector3i(k.x, k.y, k.z));
      hi[component[v]] = hi[component[v]].cwiseMax(Eigen::Vector3i(k.x, k.y, k.z));
    }
    for (std::uint32_t c = 0; c < components; ++c)
      if ((hi[c] - lo[c]).maxCoeff() + 1 < opt.min_component_extent / leaf - 1e-9) component_size[c] = 0;
  }
  for (auto n : component_size) (n >= static_cast<std::uint32_t>(opt.min_component) ? summary.components_kept : summary.components_dropped)++;

  // The voxels handed on are the tree's leaves (the finest depth's sub-voxels) that hold kept changed
  // points: the volume stage measures the change extent of each, and a finest voxel only partly
  // changed would spread its change over the rest of it.
  finest_.clear();
  const double sub_leaf = leaf / std::ldexp(1.0, levels);
  struct SubvoxelCount {
    std::uint64_t code;
    std::size_t removed, added;
  };
  std::vector<SubvoxelCount> subvoxels;
  for (std::size_t v = 0; v < changed_codes.size(); ++v) {
    const bool keep = component_size[component[v]] >= static_cast<std::uint32_t>(opt.min_component);
    subvoxels.clear();
    for (const DateView& date : dates) {
      const bool is_reference = date.sorted == &ref_sorted;
      const auto [pb, pe] = detail::pointRange(*date.sorted, changed_codes[v], depth);
      for (std::size_t j = pb; j < pe; ++j) {
        auto& flag = (*date.changed)[(*date.sorted)[j].index];
        if (!flag) continue;
        const auto& off_surface = unsupported[is_reference ? 0 : 1];
        if (!keep || (!off_surface.empty() && off_surface[(*date.sorted)[j].index])) {
          flag = 0;
          continue;
        }
        const std::uint64_t code = detail::codeAtDepth((*date.sorted)[j].key, finest);
        auto it = std::find_if(subvoxels.begin(), subvoxels.end(), [&](const SubvoxelCount& c) { return c.code == code; });
        if (it == subvoxels.end()) it = subvoxels.insert(subvoxels.end(), {code, 0, 0});
        ++(is_reference ? it->removed : it->added);
      }
    }
    if (!keep) continue;
    std::sort(subvoxels.begin(), subvoxels.end(), [](const SubvoxelCount& x, const SubvoxelCount& y) { return x.code < y.code; });
    // The score of the finest node, the deepest one examined.
    const auto [pb, pe] = detail::pointRange(ref_sorted, changed_codes[v], depth);
    double score = pb < pe ? reference_scores_[ref_sorted[pb].index] : 0.0;
    if (score == 0.0) {
      const auto [tb, te] = detail::pointRange(tgt_sorted, changed_codes[v], depth);
      if (tb < te) score = target_scores_[tgt_sorted[tb].index];
    }
    for (const SubvoxelCount& c : subvoxels) {
      const detail::VoxelKey k = detail::mortonDecode(c.code);
      ChangedVoxel cv;
      cv.center = cube_min + (Eigen::Vector3d(k.x, k.y, k.z) + Eigen::Vector3d::Constant(0.5)) * sub_leaf;
      cv.size = sub_leaf;
      cv.score = score;
      cv.depth = static_cast<std::uint8_t>(finest);
      cv.sign = ratio * static_cast<double>(c.added) > static_cast<double>(c.removed) ? 1 : -1;
      finest_.push_back(cv);
    }
  }
  summary.finest_changed_voxels = finest_.size();
  for (auto f : reference_changed_) summary.reference_changed += f;
  for (auto f : target_changed_) summary.target_changed += f;
  reportProgress(opt.progress, "points", 1.0);
  summary.seconds = secondsSince(t_start);
  return summary;
}

void HierarchicalOctreeComparator::writeOctoMap(const std::string& path) const {
  if (!tree_) throw FileError(path, "", "no octree to write: run compute() first");
  writeFileAtomically(path, [&](std::ostream& out) {
    if (!tree_->write(out)) throw FileError(path, "", "OctoMap could not write the tree");
  });
}

}  // namespace volchange
