#include "rendered_model.h"

#include <volchange/dense/synthetic_dense_accuracy.h>
#include <volchange/registration/colmap_text.h>

#include <filesystem>
#include <fstream>

namespace volchange::test {

RenderedModel renderModel(const std::string& root, const registration::SyntheticBlockOptions& flight) {
  using namespace volchange::registration;
  RenderedModel m;
  m.flight = flight;
  const SyntheticSurvey survey = renderSurvey(root, {0.0}, Eigen::Vector3d::Zero(), 0.0, 1, flight);
  m.scene = SyntheticScene::demolition(survey.scene, 0.0);
  m.cameras = survey.dates[0].truth;
  m.images = survey.dates[0].folder;
  ImageBlock block;
  for (std::size_t i = 0; i < m.cameras.size(); ++i) {
    block.cameras.push_back({m.cameras[i].intrinsics, 0, false, std::nullopt});
    BlockImage im;
    im.name = survey.dates[0].input.images[i].name;
    im.camera = static_cast<int>(i);
    im.pose = m.cameras[i].pose;
    im.registered = true;
    block.images.push_back(im);
  }
  m.sparse_poses = root + "/sparse_poses";
  writeColmapText(m.sparse_poses, block, Eigen::Vector3d::Zero());
  m.sparse = root + "/sparse";
  writeColmapText(m.sparse, block, Eigen::Vector3d::Zero());
  // Tie points: true surface points seen by two cameras or more, on a coarse grid of the images (the
  // track is not read by densify; one observation is written to keep the file well-formed).
  const auto points = dense::visibleSurfaceSamples(m.scene, m.cameras, 48, 2);
  std::ofstream out(m.sparse + "/points3D.txt");
  out.precision(12);
  for (std::size_t p = 0; p < points.size(); ++p)
    out << p + 1 << " " << points[p].x() << " " << points[p].y() << " " << points[p].z() << " 128 128 128 0.5 1 0\n";
  return m;
}

}  // namespace volchange::test
