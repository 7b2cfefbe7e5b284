#include <volchange/registration/coarse_alignment.h>

#include "clouds/local_planes.h"
#include "clouds/point_search.h"
#include "clouds/voxel_sampling.h"

#include <volchange/common/error.h>

#include <pcl/features/fpfh_omp.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <sstream>

namespace volchange::registration {

namespace {

constexpr std::size_t kMinKeypoints = 30;
constexpr int kPlaneNeighbours = 12;
/// Hypotheses kept for the final overlap vote: the best few by match count, because a repetitive scene
/// can give a wrong motion a few more agreeing matches than the right one, never more overlap.
constexpr std::size_t kFinalists = 8;

struct Keypoints {
  std::vector<Eigen::Vector3f> points;
  pcl::PointCloud<pcl::FPFHSignature33>::Ptr features;
};

Eigen::Vector3f centroidOf(const std::vector<Eigen::Vector3f>& p) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& x : p) c += x.cast<double>();
  return (c / double(std::max<std::size_t>(1, p.size()))).cast<float>();
}

Keypoints describe(const std::vector<Eigen::Vector3f>& cloud, double voxel, double feature_radius,
                   double max_variation, int threads) {
  const std::vector<Eigen::Vector3f> thin = detail::voxelCentroids(cloud, voxel);
  const detail::PointSearch search(thin);
  // A viewpoint high above the cloud's own centre orients every surface alike on both dates.
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e30f), hi = -lo;
  for (const auto& p : thin) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Eigen::Vector3f viewpoint = centroidOf(thin) + Eigen::Vector3f(0, 0, 10.0f * (hi - lo).norm() + 1.0f);
  const detail::LocalPlanes planes = detail::fitLocalPlanes(thin, search, kPlaneNeighbours, viewpoint, threads);

  auto xyz = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  auto normals = pcl::make_shared<pcl::PointCloud<pcl::Normal>>();
  xyz->resize(thin.size());
  normals->resize(thin.size());
  for (std::size_t i = 0; i < thin.size(); ++i) {
    (*xyz)[i].getVector3fMap() = thin[i];
    (*normals)[i].getNormalVector3fMap() = planes.normals[i];
    (*normals)[i].curvature = planes.variation[i];
  }
  auto keep = pcl::make_shared<pcl::Indices>();
  for (std::size_t i = 0; i < thin.size(); ++i)
    if (planes.variation[i] <= max_variation) keep->push_back(int(i));

  pcl::FPFHEstimationOMP<pcl::PointXYZ, pcl::Normal, pcl::FPFHSignature33> fpfh;
  fpfh.setNumberOfThreads(unsigned(std::max(0, threads)));
  fpfh.setInputCloud(xyz);
  fpfh.setIndices(keep);
  fpfh.setInputNormals(normals);
  fpfh.setSearchMethod(pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  fpfh.setRadiusSearch(feature_radius);
  Keypoints out;
  out.features = pcl::make_shared<pcl::PointCloud<pcl::FPFHSignature33>>();
  fpfh.compute(*out.features);
  // FPFH leaves NaN histograms where the neighbourhood was too thin; drop those keypoints.
  auto valid = pcl::make_shared<pcl::PointCloud<pcl::FPFHSignature33>>();
  for (std::size_t k = 0; k < keep->size(); ++k) {
    const auto& f = (*out.features)[k];
    if (!std::isfinite(f.histogram[0])) continue;
    out.points.push_back(thin[(*keep)[k]]);
    valid->push_back(f);
  }
  out.features = valid;
  return out;
}

struct Match {
  int target = 0;
  int reference = 0;
};

std::vector<Match> matchFeatures(const Keypoints& reference, const Keypoints& target) {
  pcl::KdTreeFLANN<pcl::FPFHSignature33> ref_tree, tgt_tree;
  ref_tree.setInputCloud(reference.features);
  tgt_tree.setInputCloud(target.features);
  std::vector<int> forward(target.points.size(), -1), backward(reference.points.size(), -1);
  pcl::Indices idx(1);
  std::vector<float> sq(1);
  for (std::size_t i = 0; i < target.points.size(); ++i)
    if (ref_tree.nearestKSearch((*target.features)[i], 1, idx, sq) == 1) forward[i] = idx[0];
  for (std::size_t j = 0; j < reference.points.size(); ++j)
    if (tgt_tree.nearestKSearch((*reference.features)[j], 1, idx, sq) == 1) backward[j] = idx[0];
  std::vector<Match> mutual, all;
  for (std::size_t i = 0; i < forward.size(); ++i) {
    if (forward[i] < 0) continue;
    all.push_back({int(i), forward[i]});
    if (backward[forward[i]] == int(i)) mutual.push_back({int(i), forward[i]});
  }
  // Mutual matches are far purer; fall back on all of them only when mutual ones are too few to vote.
  return mutual.size() >= 3 * kMinKeypoints ? mutual : all;
}

SimilarityTransform fit(const std::vector<Eigen::Vector3f>& src, const std::vector<Eigen::Vector3f>& dst,
                        bool with_scale) {
  Eigen::Matrix3Xd a(3, src.size()), b(3, dst.size());
  for (std::size_t i = 0; i < src.size(); ++i) a.col(i) = src[i].cast<double>(), b.col(i) = dst[i].cast<double>();
  const Eigen::Matrix4d m = Eigen::umeyama(a, b, with_scale);
  SimilarityTransform t;
  t.scale = with_scale ? std::cbrt(m.topLeftCorner<3, 3>().determinant()) : 1.0;
  t.rotation = m.topLeftCorner<3, 3>() / t.scale;
  t.translation = m.topRightCorner<3, 1>();
  return t;
}

}  // namespace

bool CoarseAlignment::Options::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(max_offset >= 0.0)) return fail("max_offset must be >= 0 (0: unbounded)");
  if (threads < 0) return fail("threads must be >= 0 (0: all cores)");
  if (!(max_rotation_degrees > 0.0 && max_rotation_degrees <= 180.0))
    return fail("max_rotation_degrees must be in (0, 180]");
  if (!(max_scale_change >= 0.0 && max_scale_change < 1.0)) return fail("max_scale_change must be in [0, 1)");
  if (working_points < 100) return fail("working_points must be at least 100");
  if (!(voxel >= 0.0)) return fail("voxel must be >= 0 (0: from working_points)");
  if (!(feature_radius_voxels >= 2.0)) return fail("feature_radius_voxels must be at least 2");
  if (!(inlier_voxels > 0.0)) return fail("inlier_voxels must be positive");
  if (!(max_surface_variation > 0.0)) return fail("max_surface_variation must be positive");
  if (max_iterations < 1) return fail("max_iterations must be at least 1");
  if (!(confidence > 0.0 && confidence < 1.0)) return fail("confidence must be in (0, 1)");
  if (!(min_overlap >= 0.0 && min_overlap <= 1.0)) return fail("min_overlap must be in [0, 1]");
  return true;
}

CoarseAlignment::Result CoarseAlignment::compute(const std::vector<Eigen::Vector3f>& reference,
                                                 const std::vector<Eigen::Vector3f>& target) const {
  const auto start = std::chrono::steady_clock::now();
  std::string why;
  if (!options_.IsValid(&why)) throw Error("coarse alignment: " + why);
  if (reference.size() < kMinKeypoints || target.size() < kMinKeypoints)
    throw Error("coarse alignment: a cloud has fewer than " + std::to_string(kMinKeypoints) + " points");
  Result result;
  Summary& s = result.summary;
  reportProgress(options_.progress, "coarse alignment", 0.0);

  const double spacing =
      std::max(detail::medianSpacing(reference, options_.threads), detail::medianSpacing(target, options_.threads));
  s.voxel = options_.voxel > 0.0 ? options_.voxel
                                 : detail::voxelForCount(reference, options_.working_points, 2.0 * spacing);
  const double tau = options_.inlier_voxels * s.voxel;
  const Keypoints ref = describe(reference, s.voxel, options_.feature_radius_voxels * s.voxel,
                                 options_.max_surface_variation, options_.threads);
  const Keypoints tgt = describe(target, s.voxel, options_.feature_radius_voxels * s.voxel,
                                 options_.max_surface_variation, options_.threads);
  s.reference_keypoints = ref.points.size();
  s.target_keypoints = tgt.points.size();
  if (ref.points.size() < kMinKeypoints || tgt.points.size() < kMinKeypoints)
    throw Error("coarse alignment: too few surface keypoints (" + std::to_string(ref.points.size()) + " in the "
                "reference, " + std::to_string(tgt.points.size()) + " in the target at a " +
                std::to_string(s.voxel) + " m voxel): the clouds are too small or have no surfaces");
  reportProgress(options_.progress, "coarse alignment", 0.3);

  const std::vector<Match> matches = matchFeatures(ref, tgt);
  s.correspondences = matches.size();
  if (matches.size() < 3) throw Error("coarse alignment: fewer than three feature matches");

  const bool with_scale = options_.model == TransformModel::Similarity;
  const double max_scale = with_scale ? options_.max_scale_change : 0.0;
  const double cos_max_rotation = std::cos(options_.max_rotation_degrees * M_PI / 180.0);
  const Eigen::Vector3d target_centre = centroidOf(target).cast<double>();
  auto plausible = [&](const SimilarityTransform& t) {
    if (std::abs(t.scale - 1.0) > max_scale + 1e-12) return false;
    // cos(angle) = (trace - 1) / 2
    if ((t.rotation.trace() - 1.0) / 2.0 < cos_max_rotation) return false;
    if (options_.max_offset > 0.0 && (t(target_centre) - target_centre).norm() > options_.max_offset) return false;
    return true;
  };
  auto votes = [&](const SimilarityTransform& t) {
    std::size_t n = 0;
    const Eigen::Matrix3f a = (t.scale * t.rotation).cast<float>();
    const Eigen::Vector3f b = t.translation.cast<float>();
    const float tau2 = float(tau * tau);
    for (const Match& m : matches)
      n += (a * tgt.points[m.target] + b - ref.points[m.reference]).squaredNorm() <= tau2;
    return n;
  };

  // Sample consensus: three matches whose pairwise distances agree (the cheap pre-rejection that makes
  // low inlier ratios affordable), a closed-form fit, and a vote of all matches.
  std::mt19937 rng(options_.seed);
  std::uniform_int_distribution<std::size_t> pick(0, matches.size() - 1);
  using Hypothesis = CoarseAlignment::Hypothesis;
  std::vector<Hypothesis> finalists;
  auto consider = [&](const SimilarityTransform& t) {
    const std::size_t v = votes(t);
    if (finalists.size() == kFinalists && v <= finalists.back().votes) return;
    // One finalist per distinct motion: a near-duplicate only replaces its twin when it has more votes.
    for (auto& f : finalists) {
      if ((f.transform.translation - t.translation).norm() < 2.0 * tau &&
          (f.transform.rotation.transpose() * t.rotation).trace() > 3.0 - 1e-3) {
        if (v > f.votes) f = {t, v, 0.0};
        std::sort(finalists.begin(), finalists.end(), [](const auto& x, const auto& y) { return x.votes > y.votes; });
        return;
      }
    }
    finalists.push_back({t, v, 0.0});
    std::sort(finalists.begin(), finalists.end(), [](const auto& x, const auto& y) { return x.votes > y.votes; });
    if (finalists.size() > kFinalists) finalists.pop_back();
  };
  consider(SimilarityTransform{});  // the dates may already be aligned
  const double min_edge = 2.0 * tau;
  long needed = options_.max_iterations;
  int it = 0;
  for (; it < options_.max_iterations && it < needed; ++it) {
    if ((it & 4095) == 0)
      reportProgress(options_.progress, "coarse alignment", 0.3 + 0.6 * double(it) / options_.max_iterations);
    const Match m[3] = {matches[pick(rng)], matches[pick(rng)], matches[pick(rng)]};
    bool ok = true;
    double ratio[3];
    for (int e = 0; e < 3 && ok; ++e) {
      const Match &a = m[e], &b = m[(e + 1) % 3];
      const double dt = (tgt.points[a.target] - tgt.points[b.target]).norm();
      const double dr = (ref.points[a.reference] - ref.points[b.reference]).norm();
      if (dt < min_edge || dr < min_edge) ok = false;
      ratio[e] = dr / std::max(dt, 1e-9);
      // Rigid: the edges must match within the inlier distance; similarity: their ratios must agree.
      const double tol = 2.0 * tau / std::max(dt, 1e-9);
      if (ok && std::abs(ratio[e] - 1.0) > max_scale + tol) ok = false;
    }
    if (!ok) continue;
    if (with_scale) {
      const double mean = (ratio[0] + ratio[1] + ratio[2]) / 3.0;
      for (double r : ratio)
        if (std::abs(r - mean) > 4.0 * tau / min_edge * mean) ok = false;
      if (!ok) continue;
    }
    const Eigen::Vector3f e1 = tgt.points[m[1].target] - tgt.points[m[0].target];
    const Eigen::Vector3f e2 = tgt.points[m[2].target] - tgt.points[m[0].target];
    if (e1.cross(e2).norm() < min_edge * min_edge * 0.25f) continue;  // nearly collinear: no rotation
    const SimilarityTransform t =
        fit({tgt.points[m[0].target], tgt.points[m[1].target], tgt.points[m[2].target]},
            {ref.points[m[0].reference], ref.points[m[1].reference], ref.points[m[2].reference]}, with_scale);
    if (!plausible(t)) continue;
    consider(t);
    const double w = double(finalists.front().votes) / double(matches.size());
    if (w > 0.0 && finalists.front().votes >= 6) {
      const double p = std::pow(w, 3.0);
      needed = p >= 1.0 ? 1 : long(std::ceil(std::log(1.0 - options_.confidence) / std::log1p(-p)));
      needed = std::max<long>(needed, 2000);
    }
  }
  s.iterations = it;

  // Refine each finalist on its own agreeing matches, then let the overlap of the whole thinned target
  // with the reference decide between them.
  const detail::PointSearch ref_search(ref.points);
  const std::vector<Eigen::Vector3f> target_thin = detail::voxelCentroids(target, s.voxel);
  auto overlapOf = [&](const SimilarityTransform& t) {
    std::size_t on = 0;
    for (const auto& p : target_thin) {
      float sq = 0.0f;
      if (ref_search.nearest((t(p.cast<double>())).cast<float>(), &sq) >= 0 && sq <= tau * tau) ++on;
    }
    return double(on) / double(std::max<std::size_t>(1, target_thin.size()));
  };
  double best_overlap = -1.0;
  for (Hypothesis h : finalists) {
    for (int round = 0; round < 3; ++round) {
      std::vector<Eigen::Vector3f> src, dst;
      const Eigen::Matrix3f a = (h.transform.scale * h.transform.rotation).cast<float>();
      const Eigen::Vector3f b = h.transform.translation.cast<float>();
      for (const Match& mm : matches)
        if ((a * tgt.points[mm.target] + b - ref.points[mm.reference]).squaredNorm() <= tau * tau)
          src.push_back(tgt.points[mm.target]), dst.push_back(ref.points[mm.reference]);
      if (src.size() < 6) break;
      const SimilarityTransform refined = fit(src, dst, with_scale);
      if (!plausible(refined)) break;
      h.transform = refined;
      h.votes = src.size();
    }
    const double overlap = overlapOf(h.transform);
    result.hypotheses.push_back({h.transform, h.votes, overlap});
    if (overlap > best_overlap) {
      best_overlap = overlap;
      result.transform = h.transform;
      s.consensus = h.votes;
    }
  }
  std::stable_sort(result.hypotheses.begin(), result.hypotheses.end(),
                   [](const Hypothesis& a, const Hypothesis& b) { return a.overlap > b.overlap; });
  s.overlap = std::max(0.0, best_overlap);
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (s.overlap < options_.min_overlap) {
    std::ostringstream m;
    m << "the clouds do not overlap: after the best coarse alignment only " << int(std::round(100.0 * s.overlap))
      << "% of the target lies within " << tau << " m of the reference (at least "
      << int(std::round(100.0 * options_.min_overlap)) << "% needed"
      << (options_.max_offset > 0.0 ? ", offsets up to " + std::to_string(options_.max_offset) + " m searched" : "")
      << ")";
    throw Error(m.str());
  }
  reportProgress(options_.progress, "coarse alignment", 1.0);
  return result;
}

std::string CoarseAlignment::Summary::BriefReport() const {
  std::ostringstream s;
  s << "coarse: voxel " << voxel << " m, " << correspondences << " matches, " << consensus << " agreeing, overlap "
    << int(std::round(100.0 * overlap)) << "%, " << iterations << " iterations, " << seconds << " s";
  return s.str();
}

std::string CoarseAlignment::Summary::FullReport() const {
  std::ostringstream s;
  s << "Coarse alignment (FPFH + sample consensus)\n"
    << "  working voxel        " << voxel << " m\n"
    << "  keypoints            " << reference_keypoints << " reference, " << target_keypoints << " target\n"
    << "  feature matches      " << correspondences << "\n"
    << "  agreeing matches     " << consensus << "\n"
    << "  consensus iterations " << iterations << "\n"
    << "  overlap              " << 100.0 * overlap << " %\n"
    << "  time                 " << seconds << " s\n";
  return s.str();
}

}  // namespace volchange::registration
