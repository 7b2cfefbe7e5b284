// The approximate (kd-tree) matcher against the exact one on two overlapping synthetic images: nearly the
// same matches, the same ones on every run and on any thread.

#include "synthetic_survey.h"

#include <volchange/registration/feature_matching.h>

#include <opencv2/core.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <thread>

namespace volchange::registration {
namespace {

TEST(FeatureMatching, ApproximateFindsNearlyTheExactMatchesDeterministically) {
  const auto& date = test::syntheticSurvey().dates.front();
  FeatureOptions features;
  features.max_features = 1200;
  const ImageFeatures a = extractFeatures(date.input.images[1].path, features);
  const ImageFeatures b = extractFeatures(date.input.images[2].path, features);
  MatchingOptions exact_options, approximate_options;
  exact_options.matcher = DescriptorMatcher::Exact;
  approximate_options.matcher = DescriptorMatcher::Approximate;
  FeatureMatches exact = matchDescriptors(a, b, exact_options);
  FeatureMatches approximate = matchDescriptors(a, b, approximate_options);
  ASSERT_GT(exact.size(), 200u);
  std::sort(exact.begin(), exact.end());
  std::sort(approximate.begin(), approximate.end());
  FeatureMatches common;
  std::set_intersection(exact.begin(), exact.end(), approximate.begin(), approximate.end(), std::back_inserter(common));
  std::printf("exact %zu matches, approximate %zu, %zu in common\n", exact.size(), approximate.size(), common.size());
  EXPECT_GT(common.size(), 0.9 * exact.size());
  EXPECT_GT(common.size(), 0.95 * approximate.size()) << "the approximate matcher finds matches the exact one rejects";

  // Indices built on other threads, after other uses of OpenCV's random generator, give the same matches.
  cv::theRNG().next();
  std::unique_ptr<DescriptorIndex> ia, ib;
  std::thread([&] { ia = std::make_unique<DescriptorIndex>(a, approximate_options.kd_trees); }).join();
  std::thread([&] {
    cv::theRNG() = cv::RNG(12345);
    ib = std::make_unique<DescriptorIndex>(b, approximate_options.kd_trees);
  }).join();
  FeatureMatches again = matchDescriptors(a, *ia, b, *ib, approximate_options);
  std::sort(again.begin(), again.end());
  EXPECT_EQ(again, approximate);
}

}  // namespace
}  // namespace volchange::registration
