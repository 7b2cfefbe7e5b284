// bench_alignment [POINTS]: the demolition interval of the generated series (two storeys and a wing
// removed, rubble added), its second date displaced as a GPS-georeferenced date would be, aligned by
// volchange's change-robust alignment and, from the same start, by PCL's ICP and GICP (the anchors).
// Prints one table row per (displacement, method): translation and rotation error against the truth,
// RMS on the truly stable points, and time.
// bench_alignment POINTS --no-anchors [--max-fine-samples N]: volchange align alone (N: AlignmentOptions::
// max_fine_samples: 0 turns the denser refit off, the default is 160000).
// bench_alignment --repetitive [SITES] [FIRST_SEED] [--single]: see repetitive_sites.h.

#include "repetitive_sites.h"

#include <volchange/registration/change_robust_alignment.h>
#include <volchange/registration/point_to_plane_accuracy.h>
#include <volchange/scene/demolition_scene.h>

#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types.h>
#include <pcl/registration/gicp.h>
#include <pcl/registration/icp.h>

#include <Eigen/Geometry>

#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

namespace reg = volchange::registration;
namespace scene = volchange::scene;

namespace {

struct Displacement {
  const char* name;
  Eigen::Vector3d translation;
  Eigen::Vector3d angles;  // roll, pitch, yaw, degrees
};

const Displacement kDisplacements[] = {
    {"0.5 m, 0.5 deg", {0.4, -0.3, 0.1}, {0.3, -0.2, 0.5}},
    {"5 m, 2 deg", {4.0, 3.0, -0.5}, {1.0, -1.0, 2.0}},
    {"15 m, 5 deg", {11.0, -10.0, 1.5}, {5.0, -5.0, 5.0}},
};

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// x' = c + R (x - c) + t on site-frame coordinates.
reg::SimilarityTransform displacementAbout(const Eigen::Vector3d& c, const Displacement& d) {
  reg::SimilarityTransform t;
  t.rotation = reg::SimilarityTransform::rotationFromEulerDegrees(d.angles.x(), d.angles.y(), d.angles.z());
  t.translation = c + d.translation - t.rotation * c;
  return t;
}

volchange::PointCloud moved(const volchange::PointCloud& cloud, const reg::SimilarityTransform& site) {
  volchange::PointCloud out = cloud;  // site frame = local frame (the shift is the site origin)
  for (auto& p : out.points) p = site(p.cast<double>()).cast<float>();
  return out;
}

pcl::PointCloud<pcl::PointXYZ>::Ptr thinned(const volchange::PointCloud& cloud, float leaf) {
  auto full = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (const auto& p : cloud.points) full->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  auto out = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setLeafSize(leaf, leaf, leaf);
  grid.setInputCloud(full);
  grid.filter(*out);
  return out;
}

// PCL's float matrices are orthonormal to ~1e-7 only: re-orthonormalise rather than refuse them.
reg::SimilarityTransform fromPcl(const Eigen::Matrix4f& m) {
  reg::SimilarityTransform t;
  t.rotation = Eigen::Quaterniond(m.topLeftCorner<3, 3>().cast<double>()).normalized().toRotationMatrix();
  t.translation = m.topRightCorner<3, 1>().cast<double>();
  return t;
}

/// Wall and CPU time (all threads) since construction: on a loaded machine only the CPU time compares.
struct Stopwatch {
  std::chrono::steady_clock::time_point wall = std::chrono::steady_clock::now();
  std::clock_t cpu = std::clock();
  template <class R>
  void stop(R& row) const {
    row.seconds = secondsSince(wall);
    row.cpu_seconds = double(std::clock() - cpu) / CLOCKS_PER_SEC;
  }
};

struct Row {
  Row(std::string displacement_name, std::string method_name)
      : displacement(std::move(displacement_name)), method(std::move(method_name)) {}
  std::string displacement, method;
  double translation_mm = 0, rotation_deg = 0, rms_mm = 0, seconds = 0, cpu_seconds = 0;
  bool failed = false;
  std::string note;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "--repetitive") return volchange::bench::runRepetitiveSites(argc, argv);
  const std::size_t points = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 500000;
  const bool anchors = !(argc > 2 && std::string(argv[2]) == "--no-anchors");
  // --max-fine-samples N (after the point count): AlignmentOptions::max_fine_samples (0: no denser refit; default 160000).
  reg::AlignmentOptions align_options;
  for (int k = 2; k + 1 < argc; ++k)
    if (std::string(argv[k]) == "--max-fine-samples") align_options.max_fine_samples = std::size_t(std::atol(argv[k + 1]));
  scene::SceneOptions options;
  const auto t0 = std::chrono::steady_clock::now();
  const scene::Series pair = scene::generateDemolitionPair(options, points);
  const volchange::PointCloud& reference = pair.dates[0].cloud;
  const auto& truth = pair.intervals[0];
  std::size_t changed = 0;
  for (auto x : truth.reference_changed) changed += x;
  for (auto x : truth.target_changed) changed += x;
  std::printf("demolition pair: %zu + %zu points, %.1f%% in changed space, spacing %.3f m (generated in %.1f s)\n",
              reference.size(), pair.dates[1].cloud.size(),
              100.0 * double(changed) / double(reference.size() + pair.dates[1].cloud.size()),
              pair.options.point_spacing, secondsSince(t0));

  // The scene's own residual between the two dates is part of the truth.
  const reg::SimilarityTransform residual = reg::SimilarityTransform::fromMatrix(pair.dates[0].registration_error) *
                                            reg::SimilarityTransform::fromMatrix(pair.dates[1].registration_error).inverse();
  const volchange::Bounds b = reference.bounds();
  const Eigen::Vector3d centre = 0.5 * (b.min + b.max) - reference.shift;
  std::vector<std::size_t> stable;
  for (std::size_t i = 0; i < truth.target_changed.size(); ++i)
    if (!truth.target_changed[i]) stable.push_back(i);

  // RMS point-to-plane distance of the truly stable target points after \p site_transform.
  auto stableRms = [&](const volchange::PointCloud& target, const reg::SimilarityTransform& site_transform) {
    const volchange::PointCloud aligned = moved(target, site_transform);
    reg::PointToPlaneAccuracy acc;
    acc.setInputCloud(aligned);
    acc.setReferenceCloud(reference);
    acc.setIndices(stable);
    return acc.compute().signed_distance.rms;
  };

  const float leaf = float(3.0 * pair.options.point_spacing);
  const auto reference_thin = thinned(reference, leaf);
  std::vector<Row> rows;
  for (const Displacement& d : kDisplacements) {
    const reg::SimilarityTransform gps = displacementAbout(centre, d);
    const volchange::PointCloud target = moved(pair.dates[1].cloud, gps);
    const reg::SimilarityTransform want = residual * gps.inverse();
    auto score = [&](Row& row, const reg::SimilarityTransform& got) {
      row.translation_mm = 1000.0 * (got(centre) - want(centre)).norm();
      row.rotation_deg =
          Eigen::AngleAxisd(Eigen::Quaterniond(got.rotation * want.rotation.transpose())).angle() * 180.0 / M_PI;
      row.rms_mm = 1000.0 * stableRms(target, got);
      rows.push_back(row);
      std::fprintf(stderr, "%s / %s done\n", row.displacement.c_str(), row.method.c_str());
    };

    {
      Row row{d.name, "volchange align"};
      const Stopwatch watch;
      try {
        const reg::AlignmentResult r = reg::alignToReference(reference, target, align_options);
        watch.stop(row);
        row.note = std::to_string(r.rounds) + " rounds, " + std::to_string(r.fine_samples) + " samples (lever " +
                   std::to_string(r.rotation_lever) + ")";
        score(row, r.transform);  // origin = shift: site frame
      } catch (const std::exception& e) {
        watch.stop(row);
        row.failed = true;
        row.note = e.what();
        rows.push_back(row);
      }
    }
    // The anchors from the same start (the data as they come), each on a voxel-thinned copy as a
    // practitioner would run them, with a correspondence distance that covers the displacement.
    if (!anchors) continue;
    const auto target_thin = thinned(target, leaf);
    const double reach = std::max(1.0, 1.5 * d.translation.norm());
    auto runPcl = [&](const char* name, pcl::Registration<pcl::PointXYZ, pcl::PointXYZ>& r) {
      Row row{d.name, name};
      r.setInputSource(target_thin);
      r.setInputTarget(reference_thin);
      r.setMaxCorrespondenceDistance(reach);
      r.setMaximumIterations(100);
      r.setTransformationEpsilon(1e-10);
      pcl::PointCloud<pcl::PointXYZ> out;
      const Stopwatch watch;
      r.align(out);
      watch.stop(row);
      row.note = r.hasConverged() ? "converged" : "not converged";
      score(row, fromPcl(r.getFinalTransformation()));
    };
    pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
    runPcl("PCL ICP", icp);
    pcl::GeneralizedIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> gicp;
    runPcl("PCL GICP", gicp);
  }

  std::printf("\n| displacement | method | translation error (mm) | rotation error (deg) | stable RMS (mm) | time (s) | CPU (s) | note |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---|\n");
  for (const Row& r : rows) {
    if (r.failed)
      std::printf("| %s | %s | failed | failed | - | %.1f | %.1f | %s |\n", r.displacement.c_str(), r.method.c_str(),
                  r.seconds, r.cpu_seconds, r.note.c_str());
    else
      std::printf("| %s | %s | %.1f | %.4f | %.1f | %.1f | %.1f | %s |\n", r.displacement.c_str(), r.method.c_str(),
                  r.translation_mm, r.rotation_deg, r.rms_mm, r.seconds, r.cpu_seconds, r.note.c_str());
  }
  return 0;
}
