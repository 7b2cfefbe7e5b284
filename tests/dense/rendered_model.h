#pragma once
// A rendered survey written as a COLMAP text model of its true cameras, with or without tie points: the
// input of the densify tests.

#include <volchange/registration/synthetic_survey.h>

#include <string>
#include <vector>

namespace volchange::test {

struct RenderedModel {
  registration::SyntheticScene scene;
  registration::SyntheticBlockOptions flight;
  std::vector<registration::SyntheticCamera> cameras;
  std::string images;         ///< the rendered images
  std::string sparse;         ///< cameras.txt, images.txt, points3D.txt with tie points
  std::string sparse_poses;   ///< the same with an empty points3D.txt
};

/// Renders (once per \p root) date 1 of the synthetic demolition site flown as \p flight, and writes the
/// two models under \p root.
RenderedModel renderModel(const std::string& root, const registration::SyntheticBlockOptions& flight);

}  // namespace volchange::test
