// The date-2 pose checks on a block of tie points built from known cameras (no rendering, < 1 s): a
// look-alike part re-appears 1 m from its old place, and one date-2 image is left with the pose that fits
// the fixed date's copy of it and with only the observations that pose explains, as an adjustment that
// followed the look-alike leaves it. The checks must re-estimate it to the truth, or report it when
// nothing in the fixed date confirms the true pose, and leave the sound images alone.

#include <volchange/registration/cross_date_consensus.h>
#include <volchange/registration/pose_checks.h>
#include <volchange/registration/synthetic_uav_block.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

namespace volchange::registration {
namespace {

const Eigen::Vector3d kMoved(1.0, 0.0, 0.0);

struct LookAlikeBlock {
  ImageBlock block;
  std::vector<TiePoint> tracks;  ///< as matched
  std::vector<CameraPose> truth;
  std::vector<char> on_part;     ///< per track: on the look-alike part
};

// Date 1 (fixed) and date 2 of the synthetic flight; tracks on the ground and the building's walls, 60%
// of the building re-appearing displaced by kMoved on date 2 with its texture (so matched across dates).
LookAlikeBlock makeBlock(unsigned seed) {
  LookAlikeBlock b;
  SyntheticBlockOptions flight;
  flight.seed = seed;
  std::mt19937 rng(seed + 1);
  std::normal_distribution<double> pixel_noise(0.0, 0.3), gps(0.0, 2.0);
  for (int date = 0; date < 2; ++date)
    for (const SyntheticCamera& c : syntheticBlock(flight, date)) {
      BlockCamera cam;
      cam.intrinsics = c.intrinsics;
      cam.date = date;
      cam.fixed = date == 0;
      b.block.cameras.push_back(cam);
      BlockImage im;
      im.name = "d" + std::to_string(date + 1) + "_" + std::to_string(b.block.images.size());
      im.date = date;
      im.camera = static_cast<int>(b.block.cameras.size()) - 1;
      im.pose = c.pose;
      im.registered = true;
      im.fixed = date == 0;
      im.features.width = c.intrinsics.width;
      im.features.height = c.intrinsics.height;
      im.prior.valid = true;
      im.prior.sigma_m = 2.0;
      im.prior.centre = c.pose.centre() + Eigen::Vector3d(gps(rng), gps(rng), gps(rng));
      b.block.images.push_back(im);
      b.truth.push_back(c.pose);
    }
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::Vector3d lo(-12.0, -6.0, 0.0), hi(12.0, 6.0, 9.0);
  const double part_from_x = hi.x() - 0.6 * (hi.x() - lo.x());
  for (int k = 0; k < 2400; ++k) {
    Eigen::Vector3d X;
    if (k % 2 == 0) {
      X = Eigen::Vector3d(-40.0 + 80.0 * u(rng), -40.0 + 80.0 * u(rng), 0.0);
      if (X.x() > lo.x() - 1.0 && X.x() < hi.x() + 2.0 && std::abs(X.y()) < hi.y() + 1.0) continue;  // under the building
    } else {
      X = lo + Eigen::Vector3d(u(rng), u(rng), u(rng)).cwiseProduct(hi - lo);
      const int face = k / 2 % 5;  // four walls and the roof
      if (face < 4) X[face / 2] = face % 2 ? hi[face / 2] : lo[face / 2];
      else X.z() = hi.z();
    }
    const bool part = k % 2 == 1 && X.x() > part_from_x;
    TiePoint t;
    for (int i = 0; i < static_cast<int>(b.block.images.size()); ++i) {
      BlockImage& im = b.block.images[i];
      const Eigen::Vector3d seen = part && im.date == 1 ? Eigen::Vector3d(X + kMoved) : X;
      Eigen::Vector2d uv;
      if (!b.block.intrinsicsOf(i).project(im.pose, seen, &uv) || uv.x() < 0 || uv.y() < 0 ||
          uv.x() > im.features.width - 1 || uv.y() > im.features.height - 1)
        continue;
      uv += Eigen::Vector2d(pixel_noise(rng), pixel_noise(rng));
      t.observations.push_back({i, static_cast<int>(im.features.keypoints.size())});
      im.features.keypoints.push_back(uv.cast<float>());
    }
    if (t.observations.size() < 3) continue;
    t.position = X;  // where the fixed date has it
    b.tracks.push_back(t);
    b.on_part.push_back(part ? 1 : 0);
  }
  return b;
}

// What an adjustment that followed the look-alike part leaves: \p image moved so that the part's old place
// fits it exactly, its observations that pose does not explain removed, as are the sound images'
// observations of the part.
int misplace(LookAlikeBlock& b, int image) {
  b.block.images[image].pose = CameraPose::fromRotationAndCentre(b.block.images[image].pose.rotation(),
                                                                 b.block.images[image].pose.centre() - kMoved);
  b.block.points = b.tracks;
  for (auto& p : b.block.points) p.triangulated = true;
  return b.block.removeObservationsOver(2.0);
}

// The date-2 image that sees the most of the look-alike part: the one an adjustment would misplace.
int mostOnPart(const LookAlikeBlock& b, double* part_share) {
  int best = -1;
  std::vector<int> part(b.block.images.size(), 0), all(b.block.images.size(), 0);
  for (std::size_t p = 0; p < b.tracks.size(); ++p)
    for (const auto& o : b.tracks[p].observations) {
      ++all[o.image];
      part[o.image] += b.on_part[p];
    }
  for (int i = 0; i < static_cast<int>(b.block.images.size()); ++i)
    if (b.block.images[i].date == 1 && (best < 0 || part[i] * all[best] > part[best] * all[i])) best = i;
  *part_share = static_cast<double>(part[best]) / all[best];
  return best;
}

TEST(PoseChecks, ImageFittedToALookAlikePartIsReEstimatedAndSoundImagesKept) {
  for (unsigned seed = 0; seed < 3; ++seed) {
    LookAlikeBlock b = makeBlock(seed);
    double share = 0.0;
    const int wrong = mostOnPart(b, &share);
    const int removed = misplace(b, wrong);
    const PoseCheckResult r = checkPoses(b.block, b.tracks, PoseCheckOptions(), ReconstructionOptions());
    const double error = (b.block.images[wrong].pose.centre() - b.truth[wrong].centre()).norm();
    std::printf("seed %u: %s (%.0f%% of its tie points on the part) misplaced by 1 m, %d observations removed; "
                "%d checked, %d re-estimated, %d not registered; its centre now %.4f m from the truth\n",
                seed, b.block.images[wrong].name.c_str(), 100.0 * share, removed, r.checked, r.re_estimated,
                r.unregistered, error);
    for (const auto& m : r.messages) std::printf("  %s\n", m.c_str());
    EXPECT_EQ(r.checked, static_cast<int>(b.block.images.size() / 2));
    EXPECT_EQ(r.re_estimated, 1);
    EXPECT_EQ(r.unregistered, 0);
    EXPECT_TRUE(b.block.images[wrong].registered);
    EXPECT_LT(error, 0.02);
    EXPECT_NE(b.block.images[wrong].note.find("re-estimated"), std::string::npos);
  }
}

TEST(PoseChecks, SoundBlockWithALookAlikePartRaisesNoAlarm) {
  for (unsigned seed = 0; seed < 3; ++seed) {
    LookAlikeBlock b = makeBlock(seed);
    b.block.points = b.tracks;
    for (auto& p : b.block.points) p.triangulated = true;
    b.block.removeObservationsOver(2.0);
    const PoseCheckResult r = checkPoses(b.block, b.tracks, PoseCheckOptions(), ReconstructionOptions());
    for (const auto& m : r.messages) std::printf("  seed %u: %s\n", seed, m.c_str());
    EXPECT_EQ(r.re_estimated + r.unregistered, 0) << "seed " << seed;
    for (std::size_t i = 0; i < b.block.images.size(); ++i)
      EXPECT_LT((b.block.images[i].pose.centre() - b.truth[i].centre()).norm(), 1e-9);
  }
}

// When the fixed date confirms no pose but the look-alike's (the image sees nothing else of the old
// site), the image is reported, not kept.
TEST(PoseChecks, ImageThatOnlyTheLookAlikeTiesToTheFixedDateIsReported) {
  LookAlikeBlock b = makeBlock(0);
  double share = 0.0;
  const int wrong = mostOnPart(b, &share);
  // Its matches with date 1 off the part never made it (another texture, say): only its date-mates see
  // the stable rest with it.
  for (std::size_t p = 0; p < b.tracks.size(); ++p) {
    if (b.on_part[p]) continue;
    auto& obs = b.tracks[p].observations;
    bool seen = false;
    for (const auto& o : obs) seen |= o.image == wrong;
    if (seen)
      obs.erase(std::remove_if(obs.begin(), obs.end(), [&](const Observation& o) { return b.block.images[o.image].date == 0; }),
                obs.end());
  }
  misplace(b, wrong);
  const PoseCheckResult r = checkPoses(b.block, b.tracks, PoseCheckOptions(), ReconstructionOptions());
  for (const auto& m : r.messages) std::printf("  %s\n", m.c_str());
  EXPECT_FALSE(b.block.images[wrong].registered);
  EXPECT_NE(b.block.images[wrong].note.find("not registered"), std::string::npos);
  EXPECT_EQ(r.unregistered, 1);
  EXPECT_EQ(r.re_estimated, 0);
}

// The look-alike part's tracks form a second consistent set, a smaller one in plan than the stable site;
// a date whose images all follow the look-alike is told apart from one that follows the site.
TEST(CrossDateConsensus, LookAlikeIsTheSecondSetAndABlockFollowingItIsFlagged) {
  for (unsigned seed = 0; seed < 2; ++seed) {
    LookAlikeBlock b = makeBlock(seed);
    const CrossDateConsensus sound = crossDateConsensus(b.block, b.tracks, TriangulationOptions());
    std::printf("seed %u, sound date: %s\n", seed, sound.message.c_str());
    ASSERT_EQ(sound.sets.size(), 2u);
    EXPECT_TRUE(sound.follows_stable_set);
    int part = 0, part_outside_stable = 0, stable_on_part = 0;
    for (std::size_t t = 0; t < b.tracks.size(); ++t) {
      if (sound.track_set[t] < 0) continue;
      const bool in_stable = sound.track_set[t] == sound.stable_set;
      part += b.on_part[t];
      part_outside_stable += b.on_part[t] && !in_stable ? 1 : 0;
      stable_on_part += b.on_part[t] && in_stable ? 1 : 0;
    }
    EXPECT_GT(part_outside_stable, 0.9 * part);
    EXPECT_LT(stable_on_part, 0.02 * sound.sets[sound.stable_set].tracks);

    for (auto& im : b.block.images)
      if (!im.fixed) im.pose = CameraPose::fromRotationAndCentre(im.pose.rotation(), im.pose.centre() - kMoved);
    const CrossDateConsensus bent = crossDateConsensus(b.block, b.tracks, TriangulationOptions());
    std::printf("seed %u, date following the look-alike: %s\n", seed, bent.message.c_str());
    EXPECT_FALSE(bent.follows_stable_set);
  }
}

}  // namespace
}  // namespace volchange::registration
