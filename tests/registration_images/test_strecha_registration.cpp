// A real image set the project has not tuned on: Strecha's Herz-Jesus-P25 (a walk of 25 images along a
// church), split into two dates by alternate images, priors = true centres + 0.3 m, focal prior 2.5% long.
// Every image of both dates must be registered, date 2 must land on the truth once date 1 alone is put on
// it, and Ceres must not have written to stderr. Working size reduced so that it runs in a minute or two;
// bench_registration_strecha measures the full size against COLMAP.

#include <volchange/registration/progressive_implicit_registration.h>
#include <volchange/registration/similarity_datum.h>

#include <strecha/strecha_set.h>

#include "test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>
#include <vector>

namespace volchange::registration {
namespace {

TEST(StrechaRegistration, HerzJesusP25EvenOddRegistersEveryImageOfBothDates) {
  VOLCHANGE_REQUIRE_SHARED(dir, "strecha/Herz-Jesus-P25");
  const strecha::StrechaSet set = strecha::readStrechaSet(dir);
  ASSERT_EQ(set.cameras.size(), 25u);
  const auto names = strecha::splitDates(set, strecha::Split::EvenOdd);
  std::mt19937 rng(11);
  const DateInput dates[2] = {strecha::dateInput(set, names[0], "even", 0.3, 1.025 * set.focal(), &rng),
                              strecha::dateInput(set, names[1], "odd", 0.3, 1.025 * set.focal(), &rng)};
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
      to.push_back(set.camera(im.name).centre());
    }
  ASSERT_GE(from.size(), 3u);
  const Similarity s = estimateSimilarity(from, to);
  std::vector<double> errors;
  for (const auto& im : reg.date(1).images)
    if (im.registered) errors.push_back((s.apply(im.pose.centre()) - set.camera(im.name).centre()).norm());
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
