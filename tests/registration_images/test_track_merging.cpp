// Track merging on tie points seen by known cameras (no rendering, well under a second): each point is
// seen twice by image 0 (SIFT's repeated keypoint at one place, another orientation) and once by images 1
// and 2, matched 0-1, 0-2 and 1-2 so that buildTracks must refuse one union and split the point into two
// tracks. mergeTracks must join every such pair once both are triangulated, and must not join two
// different points that a wrong match links.

#include <volchange/registration/synthetic_uav_block.h>
#include <volchange/registration/tracks.h>
#include <volchange/registration/triangulation.h>

#include <gtest/gtest.h>

#include <random>

namespace volchange::registration {
namespace {

struct SplitBlock {
  ImageBlock block;
  int points = 0;
};

SplitBlock makeBlock() {
  SplitBlock b;
  SyntheticBlockOptions flight;
  const std::vector<SyntheticCamera> cams = syntheticBlock(flight, 0);
  for (int i = 0; i < 3; ++i) {
    BlockCamera cam;
    cam.intrinsics = cams[i].intrinsics;
    b.block.cameras.push_back(cam);
    BlockImage im;
    im.name = std::to_string(i);
    im.camera = i;
    im.pose = cams[i].pose;
    im.registered = true;
    im.features.width = cam.intrinsics.width;
    im.features.height = cam.intrinsics.height;
    b.block.images.push_back(im);
  }
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j) b.block.pairs.push_back({i, j, {}});
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.3);
  std::uniform_real_distribution<double> u(-15.0, 15.0);
  auto add = [&](int image, const Eigen::Vector2d& uv) {
    auto& kp = b.block.images[image].features.keypoints;
    kp.push_back((uv + Eigen::Vector2d(noise(rng), noise(rng))).cast<float>());
    return static_cast<int>(kp.size()) - 1;
  };
  while (b.points < 200) {
    const Eigen::Vector3d X(u(rng), u(rng), 0.0);
    std::array<Eigen::Vector2d, 3> uv;
    bool seen = true;
    for (int i = 0; i < 3; ++i)
      seen = seen && b.block.intrinsicsOf(i).project(b.block.images[i].pose, X, &uv[i]) && uv[i].x() > 0 &&
             uv[i].y() > 0 && uv[i].x() < flight.width - 1 && uv[i].y() < flight.height - 1;
    if (!seen) continue;
    const int f0 = add(0, uv[0]), f0_again = add(0, uv[0]), f1 = add(1, uv[1]), f2 = add(2, uv[2]);
    b.block.pairs[0].matches.emplace_back(f0, f1);        // 0-1
    b.block.pairs[1].matches.emplace_back(f0_again, f2);  // 0-2
    b.block.pairs[2].matches.emplace_back(f1, f2);        // 1-2
    ++b.points;
  }
  return b;
}

int triangulatedWithObservations(const ImageBlock& block, std::size_t n) {
  int count = 0;
  for (const auto& p : block.points) count += p.triangulated && p.observations.size() == n ? 1 : 0;
  return count;
}

TEST(TrackMerging, TracksSplitAtARepeatedKeypointAreJoined) {
  SplitBlock b = makeBlock();
  EXPECT_EQ(buildTracks(b.block), b.points);  // one union refused per point: two tracks each
  TriangulationOptions triangulation;
  triangulateTracks(b.block, triangulation);
  ASSERT_EQ(triangulatedWithObservations(b.block, 2), 2 * b.points);
  EXPECT_EQ(mergeTracks(b.block, triangulation.max_error_px), b.points);
  EXPECT_EQ(triangulatedWithObservations(b.block, 4), b.points);
  EXPECT_EQ(triangulatedWithObservations(b.block, 2), 0);
  EXPECT_EQ(mergeTracks(b.block, triangulation.max_error_px), 0);  // nothing left to join
}

TEST(TrackMerging, AWrongMatchDoesNotJoinTwoPoints) {
  SplitBlock b = makeBlock();
  buildTracks(b.block);
  TriangulationOptions triangulation;
  triangulateTracks(b.block, triangulation);
  // Every link between the split halves is replaced by one to the next point's other half.
  ImageBlock wrong = b.block;
  auto& pair_01 = wrong.pairs[0].matches;
  auto& pair_02 = wrong.pairs[1].matches;
  auto& pair_12 = wrong.pairs[2].matches;
  pair_12.clear();
  for (std::size_t k = 0; k + 1 < pair_01.size(); ++k) pair_12.emplace_back(pair_01[k].second, pair_02[k + 1].second);
  EXPECT_EQ(mergeTracks(wrong, triangulation.max_error_px), 0);
  EXPECT_EQ(triangulatedWithObservations(wrong, 2), 2 * b.points);
}

}  // namespace
}  // namespace volchange::registration
