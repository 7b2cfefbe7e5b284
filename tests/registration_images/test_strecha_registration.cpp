// Real image sets the project has not tuned on, split into two dates, priors = true centres + 0.3 m, focal
// prior 2.5% long; every image of both dates must be registered, date 2 must land on the truth once date 1
// alone is put on it, and Ceres must not have written to stderr.
//  - Herz-Jesus-P25 (a walk of 25 images along a church) by alternate images;
//  - fountain-P11 by alternate images with a textured box rendered into date 2 through the true cameras (a
//    new structure in front of the scene, 15-33% of each date-2 image): no date-2 camera 5 cm off.
// Working size reduced so that each runs in about a minute; bench_registration_strecha measures the full
// size against COLMAP.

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

// Both dates of \p set's even / odd split registered at 640 px from the images in \p image_dir (the set's
// own when empty). Returns the date-2 centre errors after the similarity fitted on date 1's centres, sorted.
std::vector<double> registerEvenOdd(const strecha::StrechaSet& set, const std::string& image_dir) {
  const auto names = strecha::splitDates(set, strecha::Split::EvenOdd);
  std::mt19937 rng(11);
  const DateInput dates[2] = {strecha::dateInput(set, names[0], "even", 0.3, 1.025 * set.focal(), &rng, image_dir),
                              strecha::dateInput(set, names[1], "odd", 0.3, 1.025 * set.focal(), &rng, image_dir)};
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
  std::vector<double> errors;
  if (from.size() < 3) return errors;
  const Similarity s = estimateSimilarity(from, to);
  for (const auto& im : reg.date(1).images)
    if (im.registered) errors.push_back((s.apply(im.pose.centre()) - set.camera(im.name).centre()).norm());
  std::sort(errors.begin(), errors.end());
  if (!errors.empty())
    std::printf("date 2: median centre error %.1f mm, worst %.1f mm\n", 1000.0 * errors[errors.size() / 2],
                1000.0 * errors.back());
  return errors;
}

TEST(StrechaRegistration, HerzJesusP25EvenOddRegistersEveryImageOfBothDates) {
  VOLCHANGE_REQUIRE_SHARED(dir, "strecha/Herz-Jesus-P25");
  const strecha::StrechaSet set = strecha::readStrechaSet(dir);
  ASSERT_EQ(set.cameras.size(), 25u);
  const std::vector<double> errors = registerEvenOdd(set, "");
  ASSERT_EQ(errors.size(), 12u);
  const double median = errors[errors.size() / 2];
  // The cameras stand about 10 m from the facade; COLMAP self-calibrating at full size: 13.6 cm median.
  EXPECT_LT(median, 0.05);
  EXPECT_LT(errors.back(), 5.0 * std::max(median, 0.01));
}

TEST(StrechaRegistration, FountainP11BoxRenderedIntoDate2KeepsEveryCameraWithin5cm) {
  VOLCHANGE_REQUIRE_SHARED(dir, "strecha/fountain-P11");
  const strecha::StrechaSet set = strecha::readStrechaSet(dir);
  const auto names = strecha::splitDates(set, strecha::Split::EvenOdd);
  test::TempDir tmp;
  const strecha::RenderedImages rendered =
      strecha::renderObjectIntoImages(set, strecha::boxInFrontOfScene(set, names[1], 0.25), names[1], tmp.file("images"));
  ASSERT_EQ(rendered.painted.size(), names[1].size()) << "the box is in every date-2 image";
  for (const auto& [n, c] : rendered.coverage) EXPECT_GT(c, 0.10) << n;
  const std::vector<double> errors = registerEvenOdd(set, rendered.image_dir);
  ASSERT_EQ(errors.size(), names[1].size());
  EXPECT_LT(errors.back(), 0.05);
}

}  // namespace
}  // namespace volchange::registration
