// A registered date as a COLMAP text model (cameras.txt, images.txt, points3D.txt), for COLMAP, OpenMVS and
// the rest, and read back as the fixed reference the next date is registered against. Survey coordinates
// stay in double: the block is local to a UTM-sized shift, the files are global.
//
//   colmap_round_trip [folder]     a generated block: 3 x 3 nadir images at 40 m over 30 tie points

#include <volchange/registration/colmap_text.h>
#include <volchange/registration/image_block.h>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <random>
#include <string>

namespace reg = volchange::registration;

int main(int argc, char** argv) try {
  const std::string folder = argc > 1 ? argv[1] : "colmap_model";
  const Eigen::Vector3d shift(512345.0, 5123456.0, 230.0);  // global = local + shift (UTM, metres)

  reg::ImageBlock block;
  reg::BlockCamera camera;
  camera.intrinsics = reg::CameraIntrinsics::fromFocal(640, 480, 520.0);
  camera.intrinsics.params[reg::CameraIntrinsics::kK1] = -0.05;
  block.cameras.push_back(camera);

  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-15.0, 15.0), h(0.0, 4.0);
  for (int i = 0; i < 30; ++i) {
    reg::TiePoint p;
    p.position = Eigen::Vector3d(u(rng), u(rng), h(rng));
    p.triangulated = true;
    block.points.push_back(p);
  }
  const Eigen::Matrix3d nadir = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();  // world -> camera, looking down
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      reg::BlockImage im;
      im.name = "IMG_" + std::to_string(3 * r + c) + ".JPG";
      im.path = "images/" + im.name;
      im.pose = reg::CameraPose::fromRotationAndCentre(nadir, Eigen::Vector3d(8.0 * (c - 1), 8.0 * (r - 1), 40.0));
      im.registered = true;
      im.features.width = im.features.original_width = 640;
      im.features.height = im.features.original_height = 480;
      const int index = static_cast<int>(block.images.size());
      for (std::size_t p = 0; p < block.points.size(); ++p) {
        Eigen::Vector2d uv;
        if (!camera.intrinsics.project(im.pose, block.points[p].position, &uv)) continue;
        if (uv.x() < 0 || uv.y() < 0 || uv.x() > 639 || uv.y() > 479) continue;
        block.points[p].observations.push_back({index, static_cast<int>(im.features.keypoints.size())});
        im.features.keypoints.push_back(uv.cast<float>());
        im.features.colors.push_back({128, 128, 128});
      }
      block.images.push_back(im);
    }

  reg::writeColmapText(folder, block, shift);
  const reg::ImageBlock back = reg::readColmapText(folder, "images", shift);

  double centre_error = 0.0, angle_error = 0.0, focal_error = 0.0;
  for (const reg::BlockImage& im : back.images) {
    const auto original = std::find_if(block.images.begin(), block.images.end(),
                                       [&](const reg::BlockImage& o) { return o.name == im.name; });
    if (original == block.images.end()) throw std::runtime_error(im.name + ": not in the written model");
    centre_error = std::max(centre_error, (im.pose.centre() - original->pose.centre()).norm());
    angle_error = std::max(angle_error, reg::rotationAngleDegrees(im.pose.rotation(), original->pose.rotation()));
    focal_error = std::max(focal_error, std::abs(back.intrinsicsOf(0).focal() - camera.intrinsics.focal()));
  }
  std::printf("%s: %zu images, %zu cameras back; max centre error %.3g m, rotation %.3g deg, focal %.3g px\n",
              folder.c_str(), back.images.size(), back.cameras.size(), centre_error, angle_error, focal_error);
  const bool same = back.images.size() == block.images.size() && centre_error < 1e-6 && angle_error < 1e-6 && focal_error < 1e-6;
  return same ? 0 : 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "colmap_round_trip: %s\n", e.what());
  return 1;
}
