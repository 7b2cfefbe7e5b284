#pragma once
/// \file
/// transform.json: what `volchange align` found, for people and for the next program in a pipeline.
///
/// Layout: "matrix" (4x4, row-major, maps the target's file coordinates onto the reference's),
/// "origin" and "local_matrix" (the same map about the reference's shift, where the numbers are
/// readable), "translation" (m, about the origin), "rotation_degrees" {roll, pitch, yaw, angle},
/// "scale", "rms_stable_m", "sigma_m", "fraction_used", "fraction_in_changed_space", "iterations"
/// {coarse, fine, rounds}, "converged", "model", "predicted_standard_deviation" (the last fit's, a
/// floor), "standard_deviation" (checked on disjoint parts and widened; "about": the global point the
/// translations' figures hold at), "precision_check" {parts, jackknife_sectors, inflation,
/// mask}, "motions_compared" (each a
/// global "matrix" and its "agreement", best first), "decided_by", and the coarse stage's figures.

#include <volchange/registration/change_robust_alignment.h>

#include <string>

namespace volchange::registration {

/// Writes \p result as transform.json at \p path, atomically. Throws FileError on failure.
void writeTransformJson(const std::string& path, const AlignmentResult& result);

/// Reads the global map back from such a file (its "matrix"). Throws FileError on a malformed file.
SimilarityTransform readTransformJson(const std::string& path);

}  // namespace volchange::registration
