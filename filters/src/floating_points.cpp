#include "floating_points.h"

#include "flat_key_table.h"

#include <volchange/common/parallel_for.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <utility>

namespace volchange::detail {

namespace {
// A cell of edge `link`, packed in 21 bits an axis (offset so that negative cells stay apart): bit 63
// is never set, so kNoCell is no cell's key.
constexpr std::uint64_t kNoCell = ~std::uint64_t{0};
std::uint64_t cellKey(const Eigen::Array3i& c) {
  constexpr std::int64_t kOffset = 1 << 20;
  const auto field = [](std::int64_t v) { return static_cast<std::uint64_t>((v + kOffset) & 0x1fffff); };
  return field(c.x()) | (field(c.y()) << 21) | (field(c.z()) << 42);
}
Eigen::Array3i cellFromKey(std::uint64_t key) {
  constexpr std::int64_t kOffset = 1 << 20;
  const auto field = [&](int shift) { return static_cast<int>(static_cast<std::int64_t>((key >> shift) & 0x1fffff) - kOffset); };
  return {field(0), field(21), field(42)};
}
// The points of the blocks (edge \p block) by the changed points' blocks, sorted by their cells (edge
// \p cell), and each cell's range in that order. Flat tables: the blocks' set is asked once a point of
// the cloud, the cells' ranges 27 times a point judged (std::unordered_map and set cost a modulo and a
// node's cache miss each, 5% of a detection's instructions).
struct CellIndex {
  std::vector<std::pair<std::uint64_t, std::uint32_t>> by_cell;
  FlatKeyTable<std::pair<std::uint32_t, std::uint32_t>, kNoCell, MurmurSlot> cells;
};
CellIndex indexNearChanges(const std::vector<Eigen::Vector3f>& points, const std::vector<std::uint8_t>& changed, float block,
                           float cell) {
  const auto blockOf = [&](const Eigen::Vector3f& p) { return Eigen::Array3i((p / block).array().floor().cast<int>()); };
  std::vector<std::uint64_t> changed_blocks;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (changed[i]) changed_blocks.push_back(cellKey(blockOf(points[i])));
  std::sort(changed_blocks.begin(), changed_blocks.end());
  changed_blocks.erase(std::unique(changed_blocks.begin(), changed_blocks.end()), changed_blocks.end());
  FlatKeyTable<bool, kNoCell, MurmurSlot> near_change(4 * changed_blocks.size());
  for (const std::uint64_t key : changed_blocks) {
    const Eigen::Array3i b = cellFromKey(key);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) near_change.emplace(cellKey(b + Eigen::Array3i(dx, dy, dz)), true);
  }
  CellIndex index;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (near_change.find(cellKey(blockOf(points[i]))))
      index.by_cell.emplace_back(cellKey(Eigen::Array3i((points[i] / cell).array().floor().cast<int>())), static_cast<std::uint32_t>(i));
  std::sort(index.by_cell.begin(), index.by_cell.end());
  for (std::size_t b = 0; b < index.by_cell.size();) {
    std::size_t e = b + 1;
    while (e < index.by_cell.size() && index.by_cell[e].first == index.by_cell[b].first) ++e;
    index.cells.emplace(index.by_cell[b].first, std::pair{static_cast<std::uint32_t>(b), static_cast<std::uint32_t>(e)});
    b = e;
  }
  return index;
}
/// Calls \p visit(n) for each point n \p index holds in cell \p c and the 26 around it.
template <class Visit>
void forPointsAround(const CellIndex& index, const Eigen::Array3i& c, Visit&& visit) {
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        const auto* range = index.cells.find(cellKey(c + Eigen::Array3i(dx, dy, dz)));
        if (!range) continue;
        for (std::uint32_t k = range->first; k < range->second; ++k) visit(index.by_cell[k].second);
      }
}
/// The indices of the changed points.
std::vector<std::uint32_t> changedIndices(const std::vector<std::uint8_t>& changed) {
  std::vector<std::uint32_t> judged;
  for (std::size_t i = 0; i < changed.size(); ++i)
    if (changed[i]) judged.push_back(static_cast<std::uint32_t>(i));
  return judged;
}
}  // namespace

std::size_t dropFloatingChanges(const std::vector<Eigen::Vector3f>& points, std::vector<std::uint8_t>& changed, float link,
                                float min_extent) {
  if (!(link > 0.0f) || !(min_extent > 0.0f) || points.empty()) return 0;
  if (std::none_of(changed.begin(), changed.end(), [](std::uint8_t f) { return f != 0; })) return 0;
  const auto cellOf = [&](const Eigen::Vector3f& p) { return Eigen::Array3i((p / link).array().floor().cast<int>()); };
  // An exploration stops once it spans min_extent, so every point it looks at lies within min_extent +
  // link of its seed along each axis, in the blocks of that edge by the seed's: only the points of the
  // blocks by a changed point's are indexed.
  const CellIndex index = indexNearChanges(points, changed, min_extent + link, link);
  const auto& by_cell = index.by_cell;
  const auto& cells = index.cells;
  enum : std::uint8_t { kUnknown = 0, kSurface = 1, kFloating = 2, kQueued = 3 };
  std::vector<std::uint8_t> state(points.size(), kUnknown);
  std::vector<std::uint32_t> reached;
  const float link2 = link * link;
  std::size_t cleared = 0;
  for (std::size_t seed = 0; seed < points.size(); ++seed) {
    if (!changed[seed] || state[seed] != kUnknown) continue;
    // Breadth first from the seed; `reached` is the queue and, at the end, the component explored.
    reached.assign(1, static_cast<std::uint32_t>(seed));
    state[seed] = kQueued;
    Eigen::Vector3f lo = points[seed], hi = points[seed];
    bool surface = false;
    for (std::size_t q = 0; q < reached.size() && !surface; ++q) {
      const Eigen::Vector3f& p = points[reached[q]];
      const Eigen::Array3i c = cellOf(p);
      for (int dx = -1; dx <= 1 && !surface; ++dx)
        for (int dy = -1; dy <= 1 && !surface; ++dy)
          for (int dz = -1; dz <= 1 && !surface; ++dz) {
            const auto* range = cells.find(cellKey(c + Eigen::Array3i(dx, dy, dz)));
            if (!range) continue;
            for (std::uint32_t k = range->first; k < range->second; ++k) {
              const std::uint32_t n = by_cell[k].second;
              if (state[n] == kQueued || (points[n] - p).squaredNorm() >= link2) continue;
              if (state[n] == kSurface) {
                surface = true;
                break;
              }
              state[n] = kQueued;  // kFloating cannot be reached: it would have joined that component
              reached.push_back(n);
              lo = lo.cwiseMin(points[n]);
              hi = hi.cwiseMax(points[n]);
              if ((hi - lo).maxCoeff() >= min_extent) {
                surface = true;
                break;
              }
            }
          }
    }
    for (const std::uint32_t i : reached) {
      state[i] = surface ? kSurface : kFloating;
      if (!surface && changed[i]) changed[i] = 0, ++cleared;
    }
  }
  return cleared;
}

namespace {
// The least-squares plane of \p v: its centroid, returned, and its \p normal.
Eigen::Vector3f planeOf(const std::vector<Eigen::Vector3f>& v, Eigen::Vector3f& normal) {
  Eigen::Vector3f m = Eigen::Vector3f::Zero();
  for (const Eigen::Vector3f& q : v) m += q;
  m /= static_cast<float>(v.size());
  Eigen::Matrix3f cov = Eigen::Matrix3f::Zero();
  for (const Eigen::Vector3f& q : v) cov += (q - m) * (q - m).transpose();
  normal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f>(cov).eigenvectors().col(0);
  return m;
}
}  // namespace

std::vector<std::uint8_t> unsupportedChanges(const std::vector<Eigen::Vector3f>& points, const std::vector<std::uint8_t>& changed,
                                             float radius, float tolerance, std::size_t min_support, int threads) {
  std::vector<std::uint8_t> unsupported(points.size(), 0);
  if (!(radius > 0.0f) || !(tolerance > 0.0f) || min_support == 0 || points.empty()) return unsupported;
  const CellIndex index = indexNearChanges(points, changed, radius, radius);
  const auto cellOf = [&](const Eigen::Vector3f& p) { return Eigen::Array3i((p / radius).array().floor().cast<int>()); };
  const float radius2 = radius * radius;
  const std::vector<std::uint32_t> judged = changedIndices(changed);
  constexpr std::size_t kNearest = 8;  // the planes tried: through p and two of its kNearest nearest
  parallelFor(judged.size(), 256, threads, [&](std::size_t jb, std::size_t je) {
    std::vector<Eigen::Vector3f> near;  // p's neighbours within radius, relative to p
    std::vector<Eigen::Vector3f> slab;
    for (std::size_t j = jb; j < je; ++j) {
      const std::uint32_t i = judged[j];
      const Eigen::Vector3f& p = points[i];
      near.clear();
      forPointsAround(index, cellOf(p), [&](std::uint32_t n) {
        const Eigen::Vector3f v = points[n] - p;
        if (n != i && v.squaredNorm() < radius2) near.push_back(v);
      });
      // Too few points around p to hold a patch: sparse data (a wall a nadir scan grazes), judged by
      // the isolated-point rule, not this one (Autzen lost a core of agreement with M3C2 to it).
      if (near.size() < min_support) continue;
      // Whether the plane through p along \p n, fitted again on the neighbours within 3 then 2 tolerances
      // of it (the plane of three noisy points tilts by the noise over their spacing, many noises at the
      // disc's rim), holds min_support of them within the tolerance, p within 2.
      const auto holds = [&](const Eigen::Vector3f& n, const Eigen::Vector3f& m) {
        if (std::abs(n.dot(m)) > 2.0f * tolerance) return false;
        std::size_t held = 0;
        for (const Eigen::Vector3f& v : near) held += std::abs(n.dot(v - m)) <= tolerance;
        return held >= min_support;
      };
      // \p m: a point of the plane, relative to p.
      const auto supports = [&](Eigen::Vector3f n, Eigen::Vector3f m) {
        if (holds(n, m)) return true;  // most surface points: no refit needed
        for (const float band : {3.0f, 2.0f}) {
          slab.clear();
          for (const Eigen::Vector3f& v : near)
            if (std::abs(n.dot(v - m)) <= band * tolerance) slab.push_back(v);
          if (slab.size() < min_support) return false;
          m = planeOf(slab, n);
        }
        return holds(n, m);
      };
      // The plane of the whole neighbourhood first: it holds most surface points' disc.
      Eigen::Vector3f normal;
      const Eigen::Vector3f centroid = planeOf(near, normal);
      if (supports(normal, centroid)) continue;
      // An edge, a corner, a fold: the plane through p and two of its nearest neighbours on one face.
      const std::size_t k = std::min(kNearest, near.size());
      std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(k), near.end(),
                        [](const Eigen::Vector3f& a, const Eigen::Vector3f& b) { return a.squaredNorm() < b.squaredNorm(); });
      bool supported = false;
      for (std::size_t a = 0; a < k && !supported; ++a)
        for (std::size_t b = a + 1; b < k && !supported; ++b) {
          const Eigen::Vector3f n = near[a].cross(near[b]);
          const float len = n.norm();
          // Nearly in line with p: no plane (sine of the angle under 0.25).
          if (len > 0.25f * near[a].norm() * near[b].norm()) supported = supports(n / len, Eigen::Vector3f::Zero());
        }
      unsupported[i] = !supported;
    }
  });
  return unsupported;
}

std::vector<std::uint8_t> seenThroughChanges(const PointColumns& own, const std::vector<Eigen::Vector3f>& points,
                                             const std::vector<std::uint8_t>& changed, float column_radius, float surface_radius,
                                             float stand_off, float tolerance, int threads) {
  std::vector<std::uint8_t> seen_through(points.size(), 0);
  if (!(column_radius > 0.0f) || !(surface_radius > 0.0f) || !(tolerance > 0.0f) || !(stand_off >= 0.0f)) return seen_through;
  constexpr float kLevel = 0.70710678f;  // cos 45 degrees
  constexpr float h = 0.70710678f;
  const Eigen::Vector3f compass[8] = {{1, 0, 0}, {h, h, 0}, {0, 1, 0}, {-h, h, 0}, {-1, 0, 0}, {-h, -h, 0}, {0, -1, 0}, {h, -h, 0}};
  parallelFor(points.size(), 4096, threads, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      if (!changed[i]) continue;
      const Eigen::Vector3f& p = points[i];
      // Down p's column to the first point on a plane.
      float z = p.z() - stand_off;
      Eigen::Vector3f q;
      PointColumns::LocalSurface under;
      for (int step = 0; step < kSeenThroughSteps; ++step) {
        z = own.highestBelow(p, column_radius, z);
        if (!std::isfinite(z)) break;
        q = Eigen::Vector3f(p.x(), p.y(), z);
        under = own.surfaceInCylinder(q, surface_radius, z - surface_radius, z + tolerance);
        if (under.planar) break;
        z -= tolerance;
      }
      if (!std::isfinite(z) || !under.planar || std::abs(under.normal.z()) < kLevel || std::abs(under.distance) > tolerance) continue;
      // p's height over that plane (q's signed distance to it is under.distance).
      const float over = under.distance + under.normal.dot(p - q);
      if (!(std::abs(over) > stand_off)) continue;
      // That plane goes on under p on every side: not the ground by a wall's foot, nor by a box's corner.
      const Eigen::Vector3f foot = p - over * under.normal;
      bool all_round = true;
      for (const Eigen::Vector3f& direction : compass) {
        const Eigen::Vector3f along = (direction - direction.dot(under.normal) * under.normal).normalized();
        const PointColumns::Nearest n = own.nearestPoint(foot + surface_radius * along, column_radius);
        if (!n.found || std::abs(under.normal.dot(n.point - foot)) > 2.0f * tolerance) {
          all_round = false;
          break;
        }
      }
      seen_through[i] = all_round;
    }
  });
  return seen_through;
}

namespace {
/// The least-squares plane of \p v: its centroid, its unit normal, whether it is a plane (the spread
/// across it under PointColumns::kPlanarity of the spread along it) and whether \p v fills a volume.
struct FittedPlane {
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero(), normal = Eigen::Vector3f::UnitZ();
  bool planar = false;
  bool scattered = false;  ///< spread in all three directions (PointColumns::kScatter): a blob, a crown
};
FittedPlane fitPlane(const std::vector<Eigen::Vector3f>& v) {
  FittedPlane plane;
  if (v.empty()) return plane;
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3f& q : v) m += q.cast<double>();
  m /= static_cast<double>(v.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3f& q : v) cov += (q.cast<double>() - m) * (q.cast<double>() - m).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(cov);
  plane.centroid = m.cast<float>();
  plane.normal = eigen.eigenvectors().col(0).cast<float>();
  plane.planar = eigen.eigenvalues()(0) <= PointColumns::kPlanarity * eigen.eigenvalues()(1);
  plane.scattered = eigen.eigenvalues()(0) > PointColumns::kScatter * eigen.eigenvalues()(2);
  return plane;
}
}  // namespace

// PointVerdict::outlier fits the same shell but asks its plane to hold 0.9 of it: an outlier cluster
// over a surface (4-12 points, 0.3-0.5 m across, the shell's inner radius half a surface distance) has
// members in the shell off that plane, and a few of them fail it (earthworks seed 1: 12 of 25 held, the
// rest the cluster's). Here the knot is left out of the share, and must fill a volume: as a plane or
// a face or two (kPlanarity instead of kScatter) it cost the yard's moved cars 3 points a seed (cabins
// over their bodies), with the 0.9 share asked of the points beyond the knot too it kept a third of the
// effect on earthworks, with the knot out to 1.5 or 2 surface distances it cost 10-34 car points a seed.
// bench_families --no-anchors, seeds 1-3, free outliers flagged: earthworks 0.0288 / 0.0269 / 0.0232 ->
// 0.0214 / 0.0228 / 0.0204, yard 0.1196 / 0.0635 / 0.0730 -> 0.1164 / 0.0554 / 0.0682, sparse LiDAR
// 0.0392 / 0.0611 / 0.0219 -> 0.0384 / 0.0611 / 0.0219, facade unchanged; F1 equal or up on every seed,
// the yard's moved-object recall unchanged.
std::vector<std::uint8_t> knotsOffSurface(const PointColumns& own, const std::vector<Eigen::Vector3f>& points,
                                          const std::vector<std::uint8_t>& changed, float surface_radius, float off_by, int threads) {
  std::vector<std::uint8_t> knotted(points.size(), 0);
  if (!(surface_radius > 0.0f) || !(off_by > 0.0f) || points.empty()) return knotted;
  const float reach = 2.0f * surface_radius, inner = 0.5f * surface_radius;
  constexpr double kHeldShare = 0.9;  // of the shell but p's knot, as PointVerdict::outlier's kTrimmedShare
  constexpr float kLevel = 0.70710678f;  // cos 45 degrees, as seenThroughChanges
  // The same trimmed shell plane from the date's columns first (z-sorted, no copies): most changed
  // points lie on it, and only those standing off it are indexed and looked at again for their knot
  // (detect's CPU on the 500k pair, bench_detection: +17% without this, +12% with the test but the index
  // of every changed point's neighbourhood, +4% with the untrimmed shell asked first; that first test
  // gives up the knot of LiDAR seed 3, free outliers flagged 0.0210 -> 0.0219, nothing else).
  std::vector<std::uint8_t> off_plane(points.size(), 0);
  parallelFor(points.size(), 4096, threads, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      if (!changed[i]) continue;
      // On the plane of its whole shell (a surface's point): on the trimmed one too, one pass cheaper.
      const PointColumns::LocalSurface shell = own.surfaceAround(points[i], inner, reach);
      if (shell.planar && std::abs(shell.distance) <= off_by) continue;
      const PointColumns::LocalSurface around = own.surfaceAroundTrimmed(points[i], inner, reach, off_by);
      off_plane[i] = around.planar && std::abs(around.normal.z()) >= kLevel && std::abs(around.distance) > off_by;
    }
  });
  const std::vector<std::uint32_t> judged = changedIndices(off_plane);
  if (judged.empty()) return knotted;
  const CellIndex index = indexNearChanges(points, off_plane, reach, reach);
  const auto cellOf = [&](const Eigen::Vector3f& p) { return Eigen::Array3i((p / reach).array().floor().cast<int>()); };
  parallelFor(judged.size(), 256, threads, [&](std::size_t jb, std::size_t je) {
    std::vector<Eigen::Vector3f> near, shell, kept, knot;  // relative to p
    for (std::size_t j = jb; j < je; ++j) {
      const std::uint32_t i = judged[j];
      const Eigen::Vector3f& p = points[i];
      near.clear();
      shell.clear();
      forPointsAround(index, cellOf(p), [&](std::uint32_t n) {
        const Eigen::Vector3f v = points[n] - p;
        const float d = v.norm();
        if (d > reach) return;
        near.push_back(v);
        if (d >= inner) shell.push_back(v);
      });
      if (shell.size() < PointColumns::kMinPlanePoints) continue;
      const FittedPlane first = fitPlane(shell);
      kept.clear();
      for (const Eigen::Vector3f& v : shell)
        if (std::abs(first.normal.dot(v - first.centroid)) <= off_by) kept.push_back(v);
      if (kept.size() < PointColumns::kMinPlanePoints) continue;
      const FittedPlane plane = fitPlane(kept);
      const float over = -plane.normal.dot(plane.centroid);  // p's signed distance to it
      if (!plane.planar || std::abs(plane.normal.z()) < kLevel || !(std::abs(over) > off_by)) continue;
      std::size_t held = 0, knot_in_shell = 0;
      knot.clear();
      for (const Eigen::Vector3f& v : near) {
        const float off = plane.normal.dot(v - plane.centroid);
        const bool in_shell = v.norm() >= inner;
        if (std::abs(off) <= off_by) {
          held += in_shell;
        } else if (off * over > 0.0f && v.norm() <= surface_radius) {
          knot.push_back(v);
          knot_in_shell += in_shell;
        }
      }
      if (knot.size() < PointColumns::kMinPlanePoints || !fitPlane(knot).scattered) continue;
      knotted[i] = static_cast<double>(held) >= kHeldShare * static_cast<double>(shell.size() - knot_in_shell);
    }
  });
  return knotted;
}

}  // namespace volchange::detail
