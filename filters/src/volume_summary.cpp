#include <volchange/filters/volume_from_changed_voxels.h>

#include <cmath>
#include <cstdio>
#include <string>

namespace volchange {

bool VolumeFromChangedVoxels::Options::IsValid(std::string* error) const {
  auto fail = [error](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (!(grid_size >= 0.0) || !std::isfinite(grid_size)) return fail("grid_size must be >= 0 (0 = automatic)");
  if (min_points_per_cell < 1) return fail("min_points_per_cell must be >= 1");
  if (!(hole_fill_distance >= 0.0) || !std::isfinite(hole_fill_distance))
    return fail("hole_fill_distance must be >= 0 m (0 = holes are left out)");
  if (!(vertical_surface_angle_deg >= 0.0 && vertical_surface_angle_deg < 90.0))
    return fail("vertical_surface_angle_deg must be in [0, 90)");
  if (neighbours < 3) return fail("neighbours must be >= 3 (a normal needs a plane)");
  if (!(outlier_std_ratio > 0.0)) return fail("outlier_std_ratio must be > 0");
  if (threads < 0) return fail("threads must be >= 0 (0 = all cores)");
  if (!(registration_residual >= 0.0) || !std::isfinite(registration_residual))
    return fail("registration_residual must be >= 0 m (0 = what the data show)");
  return true;
}

std::string VolumeFromChangedVoxels::Summary::BriefReport() const {
  char buf[384];
  std::snprintf(buf, sizeof buf,
                "Volume: removed %.3f m3, added %.3f m3 on %zu cells of %.3f m (%d filled, %d left out); 95%% "
                "intervals: removed %.3f-%.3f, added %.3f-%.3f m3",
                removed_m3, added_m3, cells.size(), grid_size, cells_filled, cells_left_out, removed_interval.lo95(),
                removed_interval.hi95(), added_interval.lo95(), added_interval.hi95());
  return buf;
}

std::string VolumeFromChangedVoxels::Summary::FullReport() const {
  char buf[2048];
  std::snprintf(buf, sizeof buf,
                "Volume from changed voxels\n"
                "  changed voxels         %zu\n"
                "  grid size              %.4f m (%s)\n"
                "  grid                   %d x %d cells, origin (%.3f, %.3f) local\n"
                "  cells measured         %zu\n"
                "  cells with a hole      %d (height from neighbouring cells)\n"
                "  cells left out         %d (a hole with no measured neighbour within %d rings: not counted)\n"
                "  top points used        %zu reference, %zu target\n"
                "  outliers rejected      %zu\n"
                "  removed                %.4f m3\n"
                "  added                  %.4f m3\n"
                "  removed, 95%% interval  %.4f - %.4f m3 (sigma %.4f: cells %.4f, registration %.4f, edges %.4f; beyond the "
                "cells' level of detection, less chance, %.4f)\n"
                "  added, 95%% interval    %.4f - %.4f m3 (sigma %.4f: cells %.4f, registration %.4f, edges %.4f; beyond the "
                "cells' level of detection, less chance, %.4f)\n"
                "  height noise           %.4f m reference, %.4f m target (a cell's surface spread, median)\n"
                "  registration (vertical) %.4f m (1 sigma, common to every cell)\n"
                "  level of detection     %.4f m (median over the cells; %d cells under theirs)\n"
                "  time                   %.3f s\n",
                changed_voxels, grid_size, grid_size_automatic ? "chosen from the data" : "given", nx, ny,
                origin.x(), origin.y(), cells.size(), cells_filled, cells_left_out, hole_fill_rings, reference_points_used,
                target_points_used, outliers_rejected, removed_m3, added_m3, removed_interval.lo95(),
                removed_interval.hi95(), removed_interval.sigma_m3(), removed_interval.random_sigma_m3,
                removed_interval.systematic_sigma_m3, removed_interval.edge_sigma_m3, removed_interval.above_detection_m3, added_interval.lo95(),
                added_interval.hi95(), added_interval.sigma_m3(), added_interval.random_sigma_m3,
                added_interval.systematic_sigma_m3, added_interval.edge_sigma_m3, added_interval.above_detection_m3, reference_noise_m,
                target_noise_m, registration_sigma_m, median_level_of_detection_m, cells_below_detection, seconds);
  std::string report = buf;
  if (removed_interval.unseen_below_m3 + removed_interval.unseen_above_m3 + added_interval.unseen_below_m3 +
          added_interval.unseen_above_m3 > 0.0) {
    char unseen[256];
    std::snprintf(unseen, sizeof unseen,
                  "  holes' rims            removed -%.4f / +%.4f m3, added -%.4f / +%.4f m3 (a date's unseen samples: "
                  "in the 95%% intervals)\n",
                  removed_interval.unseen_below_m3, removed_interval.unseen_above_m3, added_interval.unseen_below_m3,
                  added_interval.unseen_above_m3);
    report += unseen;
  }
  if (cells_two_surface > 0)
    report += "  two-surface cells      " + std::to_string(cells_two_surface) +
              " (a date's second surface under its top: the intervals span both)\n";
  for (const std::string& w : warnings) report += "  warning: " + w + "\n";
  return report;
}

}  // namespace volchange
