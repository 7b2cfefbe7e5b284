#include <volchange/filters/hierarchical_octree_comparator.h>

#include <cstdarg>
#include <cstdio>
#include <sstream>

namespace volchange {

namespace {
std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char* fmt, ...) {
  char buffer[512];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buffer, sizeof buffer, fmt, args);
  va_end(args);
  return buffer;
}
}  // namespace

std::string HierarchicalOctreeComparator::Summary::BriefReport() const {
  return format("HierarchicalOctreeComparator: depth %d..%d (leaf %.3g m), reference %zu/%zu changed, "
                "target %zu/%zu changed, %zu changed voxels, %.3f s",
                coarse_depth, depth, leaf_size, reference_changed, reference_points, target_changed, target_points,
                finest_changed_voxels, seconds);
}

std::string HierarchicalOctreeComparator::Summary::FullReport() const {
  std::ostringstream s;
  s << BriefReport() << "\n";
  s << format("  cube: min (%.3f, %.3f, %.3f) local, edge %.3f m; %zu octree nodes; %d sub-voxels per node\n",
              cube_min.x(), cube_min.y(), cube_min.z(), cube_size, tree_nodes, subvoxels);
  s << format("  density ratio reference/target %.4f; surface distance %.4f m; plane distance %.4f m\n", density_ratio,
              surface_distance, plane_distance);
  s << "  depth   leaf (m)   threshold (1/m^6)   occupied   examined    changed   seconds\n";
  for (const DepthSummary& d : depths)
    s << format("  %5d %10.4f %19.6g %10zu %10zu %10zu %9.4f\n", d.depth, d.leaf_size, d.threshold, d.nodes_occupied,
                d.nodes_examined, d.nodes_changed, d.seconds);
  s << format("  components kept %zu, dropped %zu; points kept unchanged for lack of free-space evidence %zu\n",
              components_kept, components_dropped, points_without_free_space_evidence);
  if (!reference_sight.empty())
    s << "  free-space evidence along: reference " << reference_sight << "; target " << target_sight << "\n";
  if (own_plane_median > 0.0)
    s << format("  plane spread: cross-date median %.4f m, own noise %.4f m, used %.4f m\n", cross_plane_median,
                own_plane_median, stable_plane_median);
  for (const std::string& w : warnings) s << "  warning: " << w << "\n";
  return s.str();
}

}  // namespace volchange
