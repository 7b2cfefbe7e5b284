// A PCL chain as a PCL user writes it: crop both dates (pcl::PassThrough), thin them (pcl::VoxelGrid), keep
// the changed points (volchange::DensityChangeDetection), and measure the removed and added volume.
//
//   pcl_chain                          a generated pair: a 4 x 4 x 3 m box (48 m^3) gone from a 40 x 40 m site
//   pcl_chain before.pcd after.pcd     two clouds (PCD, PLY, LAS, XYZ: volchange's readers, no PCL io needed)
//
// Both dates are cropped to the middle 80 % of the first one's x extent and thinned to 0.2 m. Prints the counts
// and "removed_m3 <V>" / "added_m3 <V>" lines.

#include <volchange/common/cloud_io.h>
#include <volchange/common/pcl_conversion.h>
#include <volchange/filters/density_change_detection.h>
#include <volchange/filters/pcl_pair_change.h>

#include <pcl/filters/passthrough.h>
#include <pcl/common/common.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types.h>

#include <cstdio>
#include <exception>
#include <random>

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

namespace {

// Ground at 0.1 m with 1 cm of noise on both dates (sampled apart); the box only in the first.
void generatedPair(Cloud& before, Cloud& after) {
  std::mt19937 rng(7);
  std::normal_distribution<float> noise(0.0f, 0.01f);
  const auto add = [&](Cloud& c, float x, float y, float z) { c.push_back(pcl::PointXYZ(x + noise(rng), y + noise(rng), z + noise(rng))); };
  const auto under_box = [](float x, float y) { return x > 18.0f && x < 22.0f && y > 18.0f && y < 22.0f; };
  for (int i = 0; i <= 400; ++i)
    for (int j = 0; j <= 400; ++j) {
      const float x = 0.1f * i, y = 0.1f * j;
      if (!under_box(x, y)) add(before, x, y, 0.0f);
      add(after, x + 0.05f, y + 0.05f, 0.0f);
    }
  for (int i = 0; i <= 40; ++i)
    for (int j = 0; j <= 40; ++j) add(before, 18.0f + 0.1f * i, 18.0f + 0.1f * j, 3.0f);
  for (int k = 1; k < 30; ++k)
    for (int i = 0; i <= 40; ++i) {
      const float u = 18.0f + 0.1f * i, z = 0.1f * k;
      add(before, u, 18.0f, z);
      add(before, u, 22.0f, z);
      add(before, 18.0f, u, z);
      add(before, 22.0f, u, z);
    }
}

Cloud::Ptr cropAndThin(const Cloud::ConstPtr& in, float x_min, float x_max) {
  Cloud::Ptr cropped(new Cloud), thinned(new Cloud);
  pcl::PassThrough<pcl::PointXYZ> crop;  // keep the site, drop what lies beyond x_min..x_max
  crop.setInputCloud(in);
  crop.setFilterFieldName("x");
  crop.setFilterLimits(x_min, x_max);
  crop.filter(*cropped);
  pcl::VoxelGrid<pcl::PointXYZ> grid;  // one point per 0.2 m cube
  grid.setInputCloud(cropped);
  grid.setLeafSize(0.2f, 0.2f, 0.2f);
  grid.filter(*thinned);
  return thinned;
}

}  // namespace

int main(int argc, char** argv) try {
  Cloud::Ptr before(new Cloud), after(new Cloud);
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();  // global = local + shift
  if (argc == 3) {
    const auto [a, b] = volchange::readCloudPair(argv[1], argv[2]);  // one local frame for both dates
    volchange::toPcl(a, *before);
    volchange::toPcl(b, *after);
    shift = a.shift;
  } else if (argc == 1) {
    generatedPair(*before, *after);
  } else {
    std::fprintf(stderr, "usage: %s [before after]\n", argv[0]);
    return 2;
  }

  // Both dates cropped alike to the middle 80 % of the first date's x extent.
  pcl::PointXYZ lo, hi;
  pcl::getMinMax3D(*before, lo, hi);
  const float margin = 0.1f * (hi.x - lo.x);
  const Cloud::Ptr reference = cropAndThin(before, lo.x + margin, hi.x - margin);
  const Cloud::Ptr target = cropAndThin(after, lo.x + margin, hi.x - margin);
  volchange::DensityChangeDetection<pcl::PointXYZ> detect(true);
  detect.setReferenceCloud(reference);
  detect.setInputCloud(target);
  Cloud changed;
  detect.filter(changed);  // the target's changed points: here the ground the box stood on
  std::printf("reference %zu points, target %zu points\n", reference->size(), target->size());
  std::printf("target changed %zu (unchanged %zu), reference removed %zu\n", changed.size(),
              detect.getRemovedIndices()->size(), detect.getRemovedReferenceIndices().size());
  std::printf("%s\n", detect.getSummary().BriefReport().c_str());

  const volchange::VolumeFromChangedVoxels::Summary volume =
      volchange::volumeFromChangedVoxels(*reference, *target, detect.getChangedVoxels(), shift);
  std::printf("%s\nremoved_m3 %.3f\nadded_m3 %.3f\n", volume.BriefReport().c_str(), volume.removed_m3, volume.added_m3);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "pcl_chain: %s\n", e.what());
  return 1;
}
