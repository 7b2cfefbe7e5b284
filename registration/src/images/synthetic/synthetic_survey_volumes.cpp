#include <volchange/registration/synthetic_survey_volumes.h>

#include <volchange/common/error.h>

#include <algorithm>

namespace volchange::registration {

namespace {

double volume(const SyntheticBox& b) { return (b.max - b.min).cwiseMax(0.0).prod(); }

double overlap(const SyntheticBox& a, const SyntheticBox& b) {
  return (a.max.cwiseMin(b.max) - a.min.cwiseMax(b.min)).cwiseMax(0.0).prod();
}

double solidVolume(const SyntheticScene& scene) {
  double v = 0.0;
  for (std::size_t i = 0; i < scene.boxes.size(); ++i) {
    for (std::size_t j = i + 1; j < scene.boxes.size(); ++j)
      if (overlap(scene.boxes[i], scene.boxes[j]) > 0.0) throw Error("syntheticVolumeChange: a scene's boxes overlap");
    v += volume(scene.boxes[i]);
  }
  return v;
}

}  // namespace

SyntheticVolumeChange syntheticVolumeChange(const SyntheticScene& from, const SyntheticScene& to) {
  double common = 0.0;  // boxes of one date are disjoint, so the intersections of the two unions add up
  for (const auto& a : from.boxes)
    for (const auto& b : to.boxes) common += overlap(a, b);
  SyntheticVolumeChange change;
  change.removed_m3 = solidVolume(from) - common;
  change.added_m3 = solidVolume(to) - common;
  return change;
}

SyntheticVolumeChange syntheticVolumeChange(const SyntheticSurvey& survey, int from, int to) {
  const auto scene = [&](int d) {
    return SyntheticScene::demolition(survey.scene, survey.removed_fraction.at(d),
                                      d == 0 ? Eigen::Vector3d::Zero() : survey.crate_offset_after_date1);
  };
  return syntheticVolumeChange(scene(from), scene(to));
}

}  // namespace volchange::registration
