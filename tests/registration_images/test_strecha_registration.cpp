// A real image set the project has not tuned on: Strecha's Herz-Jesus-P25 (a walk of 25 images along a
// church), split into two dates by alternate images, priors = true centres + 0.3 m, focal prior 2.5% long.
// Every image of both dates must be registered, date 2 must land on the truth once date 1 alone is put on
// it, and Ceres must not have written to stderr. Working size reduced so that it runs in a minute or two;
// bench_registration_strecha measures the full size against COLMAP.

#include <volchange/registration/progressive_implicit_registration.h>
#include <volchange/registration/similarity_datum.h>

#include "test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace volchange::registration {
namespace {

namespace fs = std::filesystem;

// The camera centres of gt_dense_cameras (K, distortion, R, then C; see ../shared/README.md).
std::map<std::string, Eigen::Vector3d> trueCentres(const std::string& set) {
  std::map<std::string, Eigen::Vector3d> out;
  for (const auto& e : fs::directory_iterator(set + "/gt_dense_cameras")) {
    std::ifstream in(e.path());
    double skip;
    for (int i = 0; i < 21; ++i) in >> skip;
    Eigen::Vector3d c;
    in >> c.x() >> c.y() >> c.z();
    const std::string file = e.path().filename().string();
    out[file.substr(0, file.size() - std::string(".camera").size())] = c;
  }
  return out;
}

double trueFocal(const std::string& set) {
  std::ifstream in(set + "/images/K.txt");
  double k[9];
  for (double& v : k) in >> v;
  return 0.5 * (k[0] + k[4]);
}

TEST(StrechaRegistration, HerzJesusP25EvenOddRegistersEveryImageOfBothDates) {
  VOLCHANGE_REQUIRE_SHARED(set, "strecha/Herz-Jesus-P25");
  const auto truth = trueCentres(set);
  ASSERT_EQ(truth.size(), 25u);
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.3);
  DateInput dates[2];
  int k = 0;
  for (const auto& [name, centre] : truth) {
    ImageInput in;
    in.path = set + "/images/" + name;
    in.name = name;
    in.prior.centre = centre + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    in.prior.sigma_m = 0.3;
    in.prior.valid = true;
    in.focal_px = 1.025 * trueFocal(set);
    dates[k++ % 2].images.push_back(in);
  }
  dates[0].name = "even";
  dates[1].name = "odd";
  ProgressiveImplicitRegistration::Options opt;
  opt.features.max_image_size = 640;
  opt.features.max_features = 2000;
  opt.full_size_pixels = 0.0;
  opt.num_threads = 2;
  ProgressiveImplicitRegistration reg;
  reg.setOptions(opt);
  testing::internal::CaptureStderr();
  for (const auto& d : dates) {
    const DateSummary& s = reg.addDate(d);
    std::printf("%s\n", s.BriefReport().c_str());
  }
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(err, "") << "the library wrote to stderr";
  for (int d = 0; d < 2; ++d) {
    for (const auto& im : reg.date(d).images) EXPECT_TRUE(im.registered) << im.name << ": " << im.note;
  }
  // Date 1 onto the truth by its centres alone; date 2 measured there.
  std::vector<Eigen::Vector3d> from, to;
  for (const auto& im : reg.date(0).images)
    if (im.registered) {
      from.push_back(im.pose.centre());
      to.push_back(truth.at(im.name));
    }
  ASSERT_GE(from.size(), 3u);
  const Similarity s = estimateSimilarity(from, to);
  std::vector<double> errors;
  for (const auto& im : reg.date(1).images)
    if (im.registered) errors.push_back((s.apply(im.pose.centre()) - truth.at(im.name)).norm());
  ASSERT_FALSE(errors.empty());
  std::sort(errors.begin(), errors.end());
  const double median = errors[errors.size() / 2];
  std::printf("date 2: median centre error %.1f mm, worst %.1f mm\n", 1000.0 * median, 1000.0 * errors.back());
  // The cameras stand about 10 m from the facade; COLMAP self-calibrating at full size: 13.6 cm median.
  EXPECT_LT(median, 0.05);
  EXPECT_LT(errors.back(), 5.0 * std::max(median, 0.01));
}

}  // namespace
}  // namespace volchange::registration
