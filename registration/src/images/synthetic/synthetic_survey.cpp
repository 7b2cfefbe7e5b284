#include <volchange/registration/synthetic_survey.h>

#include <volchange/common/parallel_for.h>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

namespace volchange::registration {

SyntheticSurvey renderSurvey(const std::string& root, const std::vector<double>& removed_fraction,
                             const Eigen::Vector3d& crate_offset, double gps_sigma_m, unsigned gps_seed,
                             const SyntheticBlockOptions& flight, int num_threads,
                             const SyntheticSceneOptions& scene_options) {
  SyntheticSurvey survey;
  survey.scene = scene_options;
  survey.flight = flight;
  survey.root = root;
  survey.removed_fraction = removed_fraction;
  survey.crate_offset_after_date1 = crate_offset;
  std::mt19937 rng(gps_seed);
  std::normal_distribution<double> gps(0.0, gps_sigma_m);
  for (std::size_t d = 0; d < removed_fraction.size(); ++d) {
    SyntheticDate date;
    date.name = "d" + std::to_string(d + 1);
    date.folder = root + "/" + date.name;
    std::filesystem::create_directories(date.folder);
    const SyntheticScene scene =
        SyntheticScene::demolition(survey.scene, removed_fraction[d], d == 0 ? Eigen::Vector3d::Zero() : crate_offset);
    date.truth = syntheticBlock(survey.flight, static_cast<int>(d));
    date.input.name = date.name;
    date.priors_csv = date.folder + "/priors.csv";
    std::ofstream priors(date.priors_csv);
    priors.precision(10);
    priors << "image,x,y,z,sigma_m\n";
    std::vector<int> missing;
    for (std::size_t i = 0; i < date.truth.size(); ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "img_%02zu.png", i);
      const std::string path = date.folder + "/" + name;
      if (!std::filesystem::exists(path)) missing.push_back(static_cast<int>(i));
      ImageInput in;
      in.path = path;
      in.name = name;
      in.prior.centre = date.truth[i].pose.centre() + Eigen::Vector3d(gps(rng), gps(rng), gps(rng));
      in.prior.sigma_m = gps_sigma_m;
      in.prior.valid = true;
      in.focal_px = survey.flight.focal_px * 1.04;
      priors << name << "," << in.prior.centre.x() << "," << in.prior.centre.y() << "," << in.prior.centre.z() << ","
             << gps_sigma_m << "\n";
      date.input.images.push_back(in);
    }
    if (!missing.empty()) {
      // One camera per date (syntheticBlock), so its rays are computed once for all its images.
      const CameraIntrinsics& camera = date.truth.front().intrinsics;
      const std::vector<Eigen::Vector2d> rays = pixelRays(camera, flight.supersampling);
      parallelForEach(
          missing.size(), 1, num_threads,
          [&](int k) {
            const int i = missing[k];
            cv::imwrite(date.input.images[i].path,
                        scene.render(camera, rays, date.truth[i].pose, flight.supersampling, 100u * d + i));
          },
          {}, "rendering");
    }
    survey.dates.push_back(std::move(date));
  }
  return survey;
}

std::vector<DateAccuracy> accuracyAfterDate1Similarity(const ProgressiveImplicitRegistration& reg,
                                                       const SyntheticSurvey& survey, Similarity* date1_to_truth) {
  auto truthOf = [&](int d, const std::string& name) -> const SyntheticCamera* {
    const auto& date = survey.dates[d];
    for (std::size_t i = 0; i < date.input.images.size(); ++i)
      if (date.input.images[i].name == name) return &date.truth[i];
    return nullptr;
  };
  std::vector<Eigen::Vector3d> from, to;
  for (const auto& im : reg.date(0).images)
    if (im.registered) {
      from.push_back(im.pose.centre());
      to.push_back(truthOf(0, im.name)->pose.centre());
    }
  const Similarity s = estimateSimilarity(from, to);
  if (date1_to_truth) *date1_to_truth = s;
  std::vector<DateAccuracy> out;
  for (int d = 0; d < reg.dateCount(); ++d) {
    DateAccuracy a;
    std::vector<double> rot;
    for (const auto& im : reg.date(d).images) {
      if (!im.registered) continue;
      const SyntheticCamera* t = truthOf(d, im.name);
      const Eigen::Vector3d estimated = s.apply(im.pose.centre());
      const double e = (estimated - t->pose.centre()).norm();
      a.mean_centre_error_m += e;
      a.mean_centre_offset_m += estimated - t->pose.centre();
      if (d > 0) {
        std::size_t nearest = 0;
        for (std::size_t k = 1; k < to.size(); ++k)
          if ((to[k] - t->pose.centre()).squaredNorm() < (to[nearest] - t->pose.centre()).squaredNorm()) nearest = k;
        a.mean_relative_centre_error_m +=
            ((estimated - s.apply(from[nearest])) - (t->pose.centre() - to[nearest])).norm();
      }
      a.max_centre_error_m = std::max(a.max_centre_error_m, e);
      rot.push_back(rotationAngleDegrees(im.pose.rotation() * s.rotation.transpose(), t->pose.rotation()));
      ++a.registered;
    }
    if (a.registered > 0) {
      a.mean_centre_error_m /= a.registered;
      a.mean_relative_centre_error_m /= a.registered;
      a.mean_centre_offset_m /= a.registered;
      std::nth_element(rot.begin(), rot.begin() + rot.size() / 2, rot.end());
      a.median_rotation_error_deg = rot[rot.size() / 2];
    }
    out.push_back(a);
  }
  return out;
}

}  // namespace volchange::registration
