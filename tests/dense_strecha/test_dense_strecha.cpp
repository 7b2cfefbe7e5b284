// fountain-P11 with its true cameras, at a small working size (320 px: the whole case in about half a
// minute on 2 cores): the clouds of the even and the odd images agree to a median cloud-to-cloud distance
// within 1 GSD, and a textured wall painted into the odd images comes out flat (median distance to its plane
// within 1 GSD) and whole (90% of its area within 2 GSD of a point), and found as change between the halves
// without the facade it hides taken for removal. bench_densify_strecha measures the same
// at larger sizes, on Herz-Jesus-P25 too, with the wall as change.

#include <dense_checks/dense_checks.h>

#include <test_support.h>

#include <gtest/gtest.h>

namespace volchange::test {
namespace {

TEST(DenseStrecha, FountainHalvesAgreeAndAPaintedWallIsFlatAndWhole) {
  VOLCHANGE_REQUIRE_SHARED(set, "strecha/fountain-P11");
  TempDir work;
  dense_checks::StrechaDenseOptions options;
  options.max_image_size = 320;
  const dense_checks::StrechaDenseReport r = dense_checks::measureStrechaSet(set, work.path(), options);
  for (const auto& line : r.densify_reports) std::printf("%s\n", line.c_str());
  std::printf("halves %.3f / %.3f GSD; wall %.3f GSD from its plane, %.1f%% covered; wall flagged %zu of %zu, "
              "hidden flagged %zu of %zu, rest %zu of %zu (%.0f s)\n",
              r.even_to_odd_m / r.gsd, r.odd_to_even_m / r.gsd, r.wall.median_distance / r.wall_gsd,
              100.0 * r.wall.coverage, r.on_wall_changed, r.on_wall, r.hidden_changed, r.hidden, r.other_changed,
              r.other, r.seconds);
  ASSERT_GT(r.gsd, 0.0);
  EXPECT_LE(r.even_to_odd_m, r.gsd);
  EXPECT_LE(r.odd_to_even_m, r.gsd);
  ASSERT_GT(r.wall.points, 1000u);
  ASSERT_GT(r.wall.samples, 1000u);
  EXPECT_LE(r.wall.median_distance, r.wall_gsd);
  EXPECT_GE(r.wall.coverage, 0.9);
  // The wall as change between the halves: found, and the facade it hides from the odd images not taken for
  // removal (at 320 px 11.7% of it flagged against 1.1% of the rest; 18-21% at 512 px before sideways points
  // stopped taking their column's evidence).
  ASSERT_GT(r.hidden, 500u);
  EXPECT_GE(static_cast<double>(r.on_wall_changed), 0.9 * static_cast<double>(r.on_wall));
  EXPECT_LE(static_cast<double>(r.hidden_changed), 0.15 * static_cast<double>(r.hidden));
  EXPECT_LE(static_cast<double>(r.other_changed), 0.03 * static_cast<double>(r.other));
}

}  // namespace
}  // namespace volchange::test
