// The registration plugin, loaded through the host, gives what alignToReference and PointToPlaneAccuracy give.
#include "lattice_pair.h"

#include <volchange/plugins/plugin.h>
#include <volchange/registration/change_robust_alignment.h>
#include <volchange/registration/point_to_plane_accuracy.h>
#include <volchange/scene/demolition_scene.h>

#include "test_support.h"

#include <gmock/gmock.h>

#include <cmath>

using namespace volchange;
using namespace volchange::plugins;

namespace {

std::shared_ptr<Plugin> registrationPlugin() {
  return Plugin::load(std::string(VOLCHANGE_PLUGIN_BUILD_DIR) + "/volchange_registration.so");
}

// The target of the lattice pair displaced by a known offset, as a misregistered later date.
PointCloud displacedTarget(const test::LatticePair& pair) {
  PointCloud t = pair.target;
  for (auto& p : t.points) p += Eigen::Vector3f(0.25f, -0.15f, 0.1f);
  return t;
}

}  // namespace

TEST(RegistrationPlugin, AlignGivesTheLibraryResult) {
  // The lattice pair is almost one plane (rotation about z unconstrained): the demolition scene has walls.
  scene::SceneOptions so;
  so.dates = 2;
  so.point_spacing = 0.3;
  so.registration_residual = 0.0;
  const scene::Series series = scene::generateDemolitionSeries(so);
  test::LatticePair pair{series.dates[0].cloud, series.dates[1].cloud};
  pair.target.setShift(pair.reference.shift);
  const PointCloud target = displacedTarget(pair);
  registration::AlignmentOptions o;
  const registration::AlignmentResult expected = registration::alignToReference(pair.reference, target, o);
  const PointCloud expected_cloud = registration::applyAlignment(target, expected);

  const RunOutput out = registrationPlugin()->run("align", {&pair.reference, &target});
  const Eigen::Matrix4d m = expected.global().matrix();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) EXPECT_EQ(out.value("m" + std::to_string(r) + std::to_string(c)), m(r, c));
  EXPECT_EQ(out.value("rms"), expected.rms);
  const PointCloud& aligned = out.cloud("aligned");
  ASSERT_EQ(aligned.size(), expected_cloud.size());
  for (std::size_t i = 0; i < aligned.size(); i += 97) EXPECT_EQ(aligned.global(i), expected_cloud.global(i));
  // And the known offset is undone (the library's accuracy is tested with the library).
  double worst = 0.0;
  for (std::size_t i = 0; i < aligned.size(); i += 97) worst = std::max(worst, (aligned.global(i) - pair.target.global(i)).norm());
  EXPECT_LT(worst, 0.05);
}

TEST(RegistrationPlugin, AccuracyGivesTheLibraryDistances) {
  const test::LatticePair pair = test::makeLatticePair();
  const PointCloud target = displacedTarget(pair);
  registration::PointToPlaneAccuracy accuracy;
  accuracy.setInputCloud(target);
  accuracy.setReferenceCloud(pair.reference);
  const auto expected = accuracy.compute();

  const RunOutput out = registrationPlugin()->run("accuracy", {&target, &pair.reference});
  const ScalarField* d = out.cloud("cloud").field("distance");
  ASSERT_NE(d, nullptr);
  ASSERT_EQ(d->values.size(), accuracy.distances().size());
  for (std::size_t i = 0; i < d->values.size(); ++i) {
    if (std::isnan(accuracy.distances()[i])) EXPECT_TRUE(std::isnan(d->values[i]));
    else EXPECT_EQ(d->values[i], accuracy.distances()[i]);
  }
  EXPECT_EQ(out.value("measured"), static_cast<double>(expected.measured));
  EXPECT_EQ(out.value("rms"), expected.signed_distance.rms);
}

TEST(RegistrationPlugin, UnknownModelIsNamed) {
  const test::LatticePair pair = test::makeLatticePair();
  RunOptions o;
  o.params["model"] = "affine";
  EXPECT_THROW(
      {
        try {
          registrationPlugin()->run("align", {&pair.reference, &pair.target}, o);
        } catch (const Error& e) {
          EXPECT_THAT(e.what(), ::testing::HasSubstr("'affine' is neither rigid nor similarity"));
          throw;
        }
      },
      Error);
}
