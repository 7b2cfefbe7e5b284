// bench_alignment_determinacy [--align] [SEED] [CROP...]: is the first -> last date of the generated
// demolition series determined at all for a cloud-to-cloud fit, cropped as a survey flown for the
// building would be ("5": 5 m around the building; "5n": and 5 m around the neighbour building; "0":
// uncropped)? On the truly stable points of the last date (the true change mask), with the scene's exact
// surface normals (the same scene generated without noise gives each point's noise-free position: every
// candidate draws its noise), the 6x6 point-to-plane information matrix and the Cramer-Rao standard
// deviation of x, y, z, roll, pitch, yaw it predicts at the scene's noise. Then the fine fit itself on
// the same stable points, started from the truth: what it adds to that bound is the formulation's own
// error. Then the change detector's point verdicts on the truly aligned dates at the alignment's cell
// against the true mask (the truly changed points it calls stable, by distance to the other surface and
// to the nearest detected change), and the same fit on those verdicts. With --align also the whole
// alignment from a 15 m / 5 degree displacement.

#include <volchange/filters/hierarchical_octree_comparator.h>
#include <volchange/registration/change_robust_alignment.h>
#include <volchange/registration/point_to_plane_accuracy.h>
#include <volchange/registration/robust_point_to_plane_icp.h>
#include <volchange/scene/demolition_scene.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

namespace reg = volchange::registration;
namespace scene = volchange::scene;

namespace {

reg::SimilarityTransform surveyError(const scene::SurveyDate& d) {
  return reg::SimilarityTransform::fromMatrix(d.registration_error);
}

/// The points within \p band (m, horizontally) of the building's footprint, and of the neighbour
/// building's too when \p with_neighbour; every point for band <= 0.
std::vector<std::size_t> cropIndices(const scene::Series& series, const volchange::PointCloud& cloud, double band,
                                     bool with_neighbour) {
  std::vector<std::size_t> keep;
  volchange::Bounds site, neighbour;
  for (const auto& d : series.dates)
    for (std::size_t i = 0; i < d.cloud.size(); ++i) {
      const auto k = scene::PointClass(d.point_class[i]);
      if (k == scene::PointClass::Building) site.extend(d.cloud.global(i));
      if (k == scene::PointClass::NeighbourBuilding) neighbour.extend(d.cloud.global(i));
    }
  auto near = [&](const volchange::Bounds& b, const Eigen::Vector3d& g) {
    return (g.head<2>().array() >= b.min.head<2>().array() - band).all() &&
           (g.head<2>().array() <= b.max.head<2>().array() + band).all();
  };
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d g = cloud.global(i);
    if (band <= 0.0 || near(site, g) || (with_neighbour && near(neighbour, g))) keep.push_back(i);
  }
  return keep;
}

void moveLocal(volchange::PointCloud& c, const reg::SimilarityTransform& t) {
  for (auto& p : c.points) p = t(p.cast<double>()).cast<float>();
}

/// Each point's distance to the other cloud's (noise-free) surface.
std::vector<double> surfaceDistances(const volchange::PointCloud& clean, const volchange::PointCloud& other_clean) {
  reg::PointToPlaneAccuracy acc;
  acc.options().neighbours = 6;
  acc.setInputCloud(clean);
  acc.setReferenceCloud(other_clean);
  acc.compute();
  return acc.distances();
}

/// Points closer than tau to the other cloud's surface: the true stable space.
std::vector<std::uint8_t> stableMask(const std::vector<double>& distances, const std::vector<std::uint8_t>& point_class,
                                     double tau) {
  std::vector<std::uint8_t> stable(distances.size(), 0);
  for (std::size_t i = 0; i < distances.size(); ++i)
    stable[i] = scene::PointClass(point_class[i]) != scene::PointClass::Outlier && std::abs(distances[i]) < tau;
  return stable;
}

/// How the change detector's point verdicts, on the truly aligned dates at the alignment's cell, differ
/// from the true mask: the truly changed points it calls stable, by their distance to the other surface.
std::pair<std::vector<std::uint8_t>, std::vector<std::uint8_t>> compareVerdicts(const volchange::PointCloud& ref, const volchange::PointCloud& tgt,
                     const std::vector<double>& rdist, const std::vector<double>& tdist,
                     const std::vector<std::uint8_t>& rstable, const std::vector<std::uint8_t>& tstable,
                     const std::vector<std::uint8_t>& rclass, const std::vector<std::uint8_t>& tclass, double cell) {
  volchange::HierarchicalOctreeComparator comparator;
  volchange::HierarchicalOctreeComparator::Options options;
  options.leaf_size = cell;
  comparator.setOptions(options);
  comparator.setReferenceCloud(ref);
  comparator.setTargetCloud(tgt);
  comparator.compute();
  auto tally = [&](const char* which, const std::vector<std::uint8_t>& verdict, const std::vector<double>& dist,
                   const std::vector<std::uint8_t>& stable) {
    std::size_t missed = 0, false_alarm = 0, changed = 0, bins[5] = {0, 0, 0, 0, 0};
    for (std::size_t i = 0; i < verdict.size(); ++i) {
      changed += !stable[i];
      if (stable[i] && verdict[i]) ++false_alarm;
      if (!stable[i] && !verdict[i]) {
        ++missed;
        const double d = std::abs(dist[i]);
        ++bins[d < 0.12 ? 0 : d < 0.2 ? 1 : d < 0.5 ? 2 : d < 2.0 ? 3 : 4];
      }
    }
    std::printf("  detector at %.2f m on the truth, %s: %zu truly changed, %zu of them called stable (|d| <0.12 "
                "%zu, <0.2 %zu, <0.5 %zu, <2 %zu, more %zu), %zu truly stable called changed\n",
                cell, which, changed, missed, bins[0], bins[1], bins[2], bins[3], bins[4], false_alarm);
  };
  tally("reference", comparator.referenceChanged(), rdist, rstable);
  tally("target", comparator.targetChanged(), tdist, tstable);
  // What a radius about the detected changed points (either date) would catch of the misses that a
  // robust fit still weighs (within 0.2 m of the other surface), and what it would cost of the stable.
  std::vector<Eigen::Vector3f> detected;
  for (std::size_t i = 0; i < ref.size(); ++i)
    if (comparator.referenceChanged()[i]) detected.push_back(ref.points[i]);
  for (std::size_t i = 0; i < tgt.size(); ++i)
    if (comparator.targetChanged()[i]) detected.push_back(tgt.points[i]);
  const double radii[] = {0.2, 0.4, 0.8, 1.2, 1.6, 3.2};
  auto nearest = [&](const Eigen::Vector3f& q) {
    float best = 1e30f;
    for (const auto& d : detected) best = std::min(best, (d - q).squaredNorm());
    return std::sqrt(best);
  };
  std::size_t leak[6] = {}, lost[6] = {}, leaks = 0, stables = 0, by_class[8][2] = {};
  for (int date = 0; date < 2; ++date) {
    const auto& cloud = date ? tgt : ref;
    const auto& dist = date ? tdist : rdist;
    const auto& stable = date ? tstable : rstable;
    const auto& verdict = date ? comparator.targetChanged() : comparator.referenceChanged();
    for (std::size_t i = 0; i < cloud.size(); i += (stable[i] ? 4 : 1)) {
      if (verdict[i]) continue;
      const bool weighed_leak = !stable[i] && std::abs(dist[i]) < 0.2;
      if (!weighed_leak && !stable[i]) continue;
      const double d = nearest(cloud.points[i]);
      (weighed_leak ? leaks : stables)++;
      if (weighed_leak) ++by_class[(date ? tclass : rclass)[i] & 7][date];
      for (int k = 0; k < 6; ++k) (weighed_leak ? leak : lost)[k] += d <= radii[k];
    }
  }
  std::printf("  misses within 0.2 m: %zu; within r of a detected change (r 0.2 0.4 0.8 1.2 1.6 3.2 m):", leaks);
  for (int k = 0; k < 6; ++k) std::printf(" %zu", leak[k]);
  std::printf("; truly stable (1 in 4) %zu, of them within r:", stables);
  for (int k = 0; k < 6; ++k) std::printf(" %zu", lost[k]);
  std::printf("\n  misses within 0.2 m by class (reference/target):");
  for (int k = 0; k < 8; ++k)
    if (by_class[k][0] + by_class[k][1])
      std::printf(" %s %zu/%zu", scene::pointClassName(scene::PointClass(k)), by_class[k][0], by_class[k][1]);
  std::printf("\n");
  return {comparator.referenceChanged(), comparator.targetChanged()};
}

/// The symmetric fine fit on \p rs, \p ts from the truth: all it returns is its own error.
void fitFromTruth(const std::vector<Eigen::Vector3f>& rs, const std::vector<Eigen::Vector3f>& ts,
                  const Eigen::Vector3d& c, const char* what, bool symmetric = true) {
  reg::RobustPointToPlaneIcp icp;
  icp.options().min_constraint_ratio = 0.0;  // the error itself, even where the check would refuse
  icp.options().symmetric = symmetric;
  try {
    icp.setReference(rs);
    const auto fit = icp.align(ts, reg::SimilarityTransform());
    const Eigen::Vector3d e = fit.transform.eulerAnglesDegrees();
    const Eigen::Vector3d dt = fit.transform(c) - c;
    std::printf("  fine fit from the truth, %s: x %.2f y %.2f z %.2f mm | roll %.5f pitch %.5f yaw %.5f deg | %s\n",
                what, 1e3 * dt.x(), 1e3 * dt.y(), 1e3 * dt.z(), e.x(), e.y(), e.z(), fit.summary.BriefReport().c_str());
  } catch (const std::exception& ex) {
    std::printf("  fine fit from the truth, %s: %s\n", what, ex.what());
  }
}

void report(const char* what, const Eigen::Matrix<double, 6, 6>& h, double sigma2) {
  const Eigen::Matrix<double, 6, 6> cov = sigma2 * h.inverse();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(h);
  std::printf("  %-34s sd x %.2f y %.2f z %.2f mm | roll %.5f pitch %.5f yaw %.5f deg | min eig %.3g (%s)\n", what,
              1e3 * std::sqrt(cov(3, 3)), 1e3 * std::sqrt(cov(4, 4)), 1e3 * std::sqrt(cov(5, 5)),
              std::sqrt(cov(0, 0)) * 180.0 / M_PI, std::sqrt(cov(1, 1)) * 180.0 / M_PI,
              std::sqrt(cov(2, 2)) * 180.0 / M_PI, eig.eigenvalues()(0),
              eig.eigenvectors().col(0).head<3>().norm() > 0.7 ? "rotation" : "translation");
}

}  // namespace

int main(int argc, char** argv) {
  // [--align] SEED CROP...: "5" = 5 m around the building; "5n" = and 5 m around the neighbour
  // building too; "0" = uncropped. --align also runs the whole alignment from a GPS-sized displacement.
  int a = 1;
  const bool with_alignment = argc > a && std::string(argv[a]) == "--align";
  a += with_alignment;
  const std::uint32_t seed = argc > a ? std::uint32_t(std::atoi(argv[a])) : 1;
  std::vector<std::string> bands;
  for (++a; a < argc; ++a) bands.push_back(argv[a]);
  if (bands.empty()) bands = {"5", "10", "0"};

  scene::SceneOptions o;
  o.seed = seed;
  o.dates = scene::kMaxDates;
  o.point_spacing = 0.2;
  const scene::Series noisy = scene::generateDemolitionSeries(o);
  scene::SceneOptions oc = o;
  oc.noise_sigma = 0.0;
  const scene::Series clean = scene::generateDemolitionSeries(oc);
  const auto& r_noisy = noisy.dates.front();
  const auto& t_noisy = noisy.dates.back();
  if (clean.dates.front().cloud.size() != r_noisy.cloud.size() || clean.dates.back().cloud.size() != t_noisy.cloud.size()) {
    std::fprintf(stderr, "the noise-free scene does not sample the same points\n");
    return 1;
  }
  const reg::SimilarityTransform residual = surveyError(r_noisy) * surveyError(t_noisy).inverse();
  const double tau = noisy.intervals[0].tau;
  std::printf("seed %u, spacing %.2f m, noise %.3f m, tau %.3f m\n", seed, o.point_spacing, o.noise_sigma, tau);

  for (const std::string& crop : bands) {
    const double band = std::atof(crop.c_str());
    const bool with_neighbour = crop.back() == 'n';
    const auto ri = cropIndices(noisy, r_noisy.cloud, band, with_neighbour);
    const auto ti = cropIndices(noisy, t_noisy.cloud, band, with_neighbour);
    volchange::PointCloud ref = r_noisy.cloud.subset(ri), tgt = t_noisy.cloud.subset(ti);
    volchange::PointCloud ref_clean = clean.dates.front().cloud.subset(ri), tgt_clean = clean.dates.back().cloud.subset(ti);
    std::vector<std::uint8_t> rclass, tclass;
    for (std::size_t i : ri) rclass.push_back(r_noisy.point_class[i]);
    for (std::size_t i : ti) tclass.push_back(t_noisy.point_class[i]);
    moveLocal(tgt, residual);
    moveLocal(tgt_clean, residual);
    const auto tdist = surfaceDistances(tgt_clean, ref_clean), rdist = surfaceDistances(ref_clean, tgt_clean);
    const auto tstable = stableMask(tdist, tclass, tau), rstable = stableMask(rdist, rclass, tau);

    std::size_t changed = 0;
    for (auto s : tstable) changed += !s;
    for (auto s : rstable) changed += !s;
    const double fraction = double(changed) / double(tstable.size() + rstable.size());

    // Information of the truly stable target points on their exact normals, about their centroid.
    std::vector<Eigen::Vector3d> p, n;
    std::vector<std::uint8_t> cls;
    std::size_t crowns = 0;
    for (std::size_t i = 0; i < tgt.size(); ++i) {
      if (!tstable[i]) continue;
      const Eigen::Vector3d d = tgt.points[i].cast<double>() - tgt_clean.points[i].cast<double>();
      if (d.norm() < 1e-7) continue;  // a zero draw: no direction to read
      const Eigen::Vector3d nn = d.normalized();
      // Crowns sway between dates: stable by label, not a surface to register on.
      if (scene::PointClass(tclass[i]) == scene::PointClass::Vegetation && std::abs(nn.z()) > 1e-3) {
        ++crowns;
        continue;
      }
      p.push_back(tgt_clean.points[i].cast<double>());
      n.push_back(nn);
      cls.push_back(tclass[i]);
    }
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& q : p) c += q;
    c /= double(p.size());
    Eigen::Matrix<double, 6, 6> h = Eigen::Matrix<double, 6, 6>::Zero(), h_without_building = h;
    std::size_t horizontal = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      Eigen::Matrix<double, 6, 1> j;
      j << (p[i] - c).cross(n[i]), n[i];
      h += j * j.transpose();
      if (scene::PointClass(cls[i]) != scene::PointClass::Building) h_without_building += j * j.transpose();
      horizontal += std::abs(n[i].z()) < 0.5;
    }
    std::printf("crop %s: %zu + %zu points, %.1f%% in changed space; %zu stable target points on surfaces, %zu of "
                "them facing sideways (|nz| < 0.5), %zu crown points left out\n",
                crop.c_str(), ref.size(), tgt.size(), 100.0 * fraction,
                p.size(), horizontal, crowns);
    // Both dates carry the noise: the reference surface is known only through its own samples.
    const double s2 = o.noise_sigma * o.noise_sigma;
    report("Cramer-Rao, target noise only", h, s2);
    report("Cramer-Rao, both dates' noise", h, 2.0 * s2);
    report("both, slab (building) points left out", h_without_building, 2.0 * s2);
    report("both, scaled to 40000 samples", h * (40000.0 / double(p.size())), 2.0 * s2);
    {
      // The alignment's constraint ratio on the exact normals (rotations scaled by the RMS radius).
      double r2 = 0.0;
      for (const auto& q : p) r2 += (q - c).squaredNorm();
      const double radius = std::sqrt(r2 / double(p.size()));
      Eigen::Matrix<double, 6, 6> scaled = h;
      scaled.topRows<3>() /= radius;
      scaled.leftCols<3>() /= radius;
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(scaled);
      std::printf("  constraint ratio on the exact normals %.3g (radius %.1f m)\n",
                  eig.eigenvalues()(0) / eig.eigenvalues()(5), radius);
    }

    // The fine fit on the truly stable points, from the truth: all it returns is its own error.
    std::vector<Eigen::Vector3f> rs, ts;
    for (std::size_t i = 0; i < ref.size(); ++i)
      if (rstable[i]) rs.push_back(ref.points[i]);
    for (std::size_t i = 0; i < tgt.size(); ++i)
      if (tstable[i] && scene::PointClass(tclass[i]) != scene::PointClass::Vegetation)
        ts.push_back(tgt.points[i]);
    fitFromTruth(rs, ts, c, "true mask, target to reference only", false);
    fitFromTruth(rs, ts, c, "true mask, symmetric");

    const auto [rchanged, tchanged] =
        compareVerdicts(ref, tgt, rdist, tdist, rstable, tstable, rclass, tclass, 8.0 * o.point_spacing);
    // The same fit on the detector's point verdicts: all of them, then without its misses near the
    // other surface (what a robust fit still weighs), then without every miss.
    const std::pair<double, const char*> leave_outs[] = {{0.0, "detector's point verdicts"},
                                                         {0.2, "detector's verdicts, misses within 0.2 m left out"},
                                                         {1e30, "detector's verdicts, every miss left out"}};
    for (const auto& [leave_out, what] : leave_outs) {
      std::vector<Eigen::Vector3f> rv, tv;
      for (std::size_t i = 0; i < ref.size(); ++i)
        if (!rchanged[i] && (rstable[i] || std::abs(rdist[i]) >= leave_out)) rv.push_back(ref.points[i]);
      for (std::size_t i = 0; i < tgt.size(); ++i)
        if (!tchanged[i] && (tstable[i] || std::abs(tdist[i]) >= leave_out)) tv.push_back(tgt.points[i]);
      fitFromTruth(rv, tv, c, what);
    }
    if (!with_alignment) continue;
    // The whole alignment from a GPS-sized displacement (15 m, 5 degrees about every axis).
    const Eigen::Vector3d centre = ref.bounds().min * 0.5 + ref.bounds().max * 0.5 - ref.shift;  // local
    reg::SimilarityTransform gps;
    gps.rotation = reg::SimilarityTransform::rotationFromEulerDegrees(5.0, -5.0, 5.0);
    gps.translation = centre + Eigen::Vector3d(12.0, -9.0, 1.5) - gps.rotation * centre;
    volchange::PointCloud displaced = tgt;
    moveLocal(displaced, gps);
    try {
      const reg::AlignmentResult r = reg::alignToReference(ref, displaced);
      const reg::SimilarityTransform error = r.transform * gps;  // identity when exact
      std::printf("  alignment from 15 m / 5 deg: %.2f mm at the centre, %.5f deg | %s\n",
                  1e3 * (error(centre) - centre).norm(), error.rotationAngleDegrees(), r.BriefReport().c_str());
    } catch (const std::exception& ex) {
      std::printf("  alignment from 15 m / 5 deg: refused: %s\n", ex.what());
    }
  }
  return 0;
}
