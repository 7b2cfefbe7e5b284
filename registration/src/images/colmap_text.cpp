#include <volchange/registration/colmap_text.h>

#include <volchange/common/atomic_file.h>
#include <volchange/common/error.h>

#include <Eigen/Geometry>

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

namespace volchange::registration {

namespace {

// COLMAP puts the centre of the first pixel at 0.5, OpenCV at 0.
constexpr double kColmapPixelOffset = 0.5;

Eigen::Vector2d toColmapPixel(const CameraIntrinsics& c, const Eigen::Vector2d& working) {
  return (working.array() + 0.5) * c.scale_to_original - 0.5 + kColmapPixelOffset;
}

}  // namespace

void writeColmapText(const std::string& folder, const ImageBlock& model, const Eigen::Vector3d& shift) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) throw FileError(folder, "", "cannot create the folder: " + ec.message());

  writeFileAtomically(folder + "/cameras.txt", [&](std::ostream& out) {
    out << std::setprecision(17);
    out << "# Camera list with one line of data per camera:\n#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n"
        << "# Number of cameras: " << model.cameras.size() << "\n";
    for (std::size_t c = 0; c < model.cameras.size(); ++c) {
      const CameraIntrinsics k = model.cameras[c].intrinsics.atOriginalSize();
      const auto& p = k.params;
      out << c + 1 << " FULL_OPENCV " << k.width << " " << k.height << " " << p[CameraIntrinsics::kFocal] << " "
          << p[CameraIntrinsics::kFocal] << " " << p[CameraIntrinsics::kCx] + kColmapPixelOffset << " "
          << p[CameraIntrinsics::kCy] + kColmapPixelOffset << " " << p[CameraIntrinsics::kK1] << " "
          << p[CameraIntrinsics::kK2] << " " << p[CameraIntrinsics::kP1] << " " << p[CameraIntrinsics::kP2] << " "
          << p[CameraIntrinsics::kK3] << " 0 0 0\n";
    }
  });

  // Per image, the list of its observations of tie points, in the order written as POINTS2D.
  std::vector<std::vector<std::pair<int, int>>> points2d(model.images.size());  // (point id, feature)
  std::map<std::pair<int, int>, int> point2d_index;                            // (image, point) -> idx
  for (std::size_t p = 0; p < model.points.size(); ++p)
    for (const auto& o : model.points[p].observations) {
      if (!model.images[o.image].registered) continue;
      point2d_index[{o.image, static_cast<int>(p)}] = static_cast<int>(points2d[o.image].size());
      points2d[o.image].emplace_back(static_cast<int>(p), o.feature);
    }

  writeFileAtomically(folder + "/images.txt", [&](std::ostream& out) {
    out << std::setprecision(17);
    out << "# Image list with two lines of data per image:\n"
           "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n#   POINTS2D[] as (X, Y, POINT3D_ID)\n"
        << "# Number of images: " << model.registeredCount() << "\n";
    for (std::size_t i = 0; i < model.images.size(); ++i) {
      const BlockImage& im = model.images[i];
      if (!im.registered) continue;
      const Eigen::Matrix3d R = im.pose.rotation();
      const Eigen::Quaterniond q(R);
      const Eigen::Vector3d t = im.pose.translation() - R * shift;
      out << i + 1 << " " << q.w() << " " << q.x() << " " << q.y() << " " << q.z() << " " << t.x() << " " << t.y() << " "
          << t.z() << " " << im.camera + 1 << " " << im.name << "\n";
      const CameraIntrinsics& cam = model.intrinsicsOf(static_cast<int>(i));
      bool first = true;
      for (const auto& [point, feature] : points2d[i]) {
        const Eigen::Vector2d uv = toColmapPixel(cam, im.features.keypoints[feature].cast<double>());
        out << (first ? "" : " ") << uv.x() << " " << uv.y() << " " << point + 1;
        first = false;
      }
      out << "\n";
    }
  });

  writeFileAtomically(folder + "/points3D.txt", [&](std::ostream& out) {
    out << std::setprecision(17);
    out << "# 3D point list with one line of data per point:\n"
           "#   POINT3D_ID, X, Y, Z, R, G, B, ERROR, TRACK[] as (IMAGE_ID, POINT2D_IDX)\n"
        << "# Number of points: " << model.points.size() << "\n";
    for (std::size_t p = 0; p < model.points.size(); ++p) {
      const TiePoint& tp = model.points[p];
      double error = 0.0;
      int n = 0;
      std::array<int, 3> rgb{0, 0, 0};
      for (const auto& o : tp.observations) {
        if (!model.images[o.image].registered) continue;
        error += model.reprojectionError(o, tp.position) * model.intrinsicsOf(o.image).scale_to_original;
        const auto& c = model.images[o.image].features.colors[o.feature];
        for (int k = 0; k < 3; ++k) rgb[k] += c[k];
        ++n;
      }
      if (n == 0) continue;
      const Eigen::Vector3d X = tp.position + shift;
      out << p + 1 << " " << X.x() << " " << X.y() << " " << X.z() << " " << rgb[0] / n << " " << rgb[1] / n << " "
          << rgb[2] / n << " " << error / n;
      for (const auto& o : tp.observations)
        if (model.images[o.image].registered)
          out << " " << o.image + 1 << " " << point2d_index.at({o.image, static_cast<int>(p)});
      out << "\n";
    }
  });
}

namespace {

std::ifstream openModelFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw FileError(path, "", "cannot open (expected a COLMAP text model: cameras.txt, images.txt)");
  return in;
}

bool dataLine(std::istream& in, std::string* line, int* number) {
  while (std::getline(in, *line)) {
    ++*number;
    const auto b = line->find_first_not_of(" \t\r");
    if (b != std::string::npos && (*line)[b] != '#') return true;
  }
  return false;
}

}  // namespace

ImageBlock readColmapText(const std::string& folder, const std::string& images_folder, const Eigen::Vector3d& shift) {
  ImageBlock block;
  std::map<long, int> camera_index;
  {
    const std::string path = folder + "/cameras.txt";
    std::ifstream in = openModelFile(path);
    std::string line;
    int number = 0;
    while (dataLine(in, &line, &number)) {
      std::istringstream s(line);
      long id;
      std::string model;
      int w, h;
      std::vector<double> p;
      double v;
      if (!(s >> id >> model >> w >> h)) throw FileError(path, "line " + std::to_string(number), "expected CAMERA_ID MODEL WIDTH HEIGHT PARAMS");
      while (s >> v) p.push_back(v);
      CameraIntrinsics c = CameraIntrinsics::fromFocal(w, h, 1.0);
      auto need = [&](std::size_t n) {
        if (p.size() != n)
          throw FileError(path, "line " + std::to_string(number),
                          model + " needs " + std::to_string(n) + " parameters, found " + std::to_string(p.size()));
      };
      using I = CameraIntrinsics;
      if (model == "SIMPLE_PINHOLE" || model == "SIMPLE_RADIAL" || model == "RADIAL") {
        need(model == "SIMPLE_PINHOLE" ? 3 : model == "SIMPLE_RADIAL" ? 4 : 5);
        c.params[I::kFocal] = p[0];
        c.params[I::kCx] = p[1];
        c.params[I::kCy] = p[2];
        if (p.size() > 3) c.params[I::kK1] = p[3];
        if (p.size() > 4) c.params[I::kK2] = p[4];
      } else if (model == "PINHOLE" || model == "OPENCV" || model == "FULL_OPENCV") {
        need(model == "PINHOLE" ? 4 : model == "OPENCV" ? 8 : 12);
        // One focal length in our model: a camera with non-square pixels is taken at the mean.
        c.params[I::kFocal] = 0.5 * (p[0] + p[1]);
        c.params[I::kCx] = p[2];
        c.params[I::kCy] = p[3];
        if (p.size() >= 8) {
          c.params[I::kK1] = p[4];
          c.params[I::kK2] = p[5];
          c.params[I::kP1] = p[6];
          c.params[I::kP2] = p[7];
        }
        if (p.size() == 12) {
          c.params[I::kK3] = p[8];
          if (p[9] != 0.0 || p[10] != 0.0 || p[11] != 0.0)
            throw FileError(path, "line " + std::to_string(number), "FULL_OPENCV with k4..k6 is not supported");
        }
      } else {
        throw FileError(path, "line " + std::to_string(number), "camera model " + model + " is not supported");
      }
      c.params[I::kCx] -= kColmapPixelOffset;
      c.params[I::kCy] -= kColmapPixelOffset;
      camera_index[id] = static_cast<int>(block.cameras.size());
      block.cameras.push_back({c, 0, false});
    }
  }
  const std::string path = folder + "/images.txt";
  std::ifstream in = openModelFile(path);
  std::string line;
  int number = 0;
  while (dataLine(in, &line, &number)) {
    std::istringstream s(line);
    long id, camera;
    double qw, qx, qy, qz, tx, ty, tz;
    std::string name;
    if (!(s >> id >> qw >> qx >> qy >> qz >> tx >> ty >> tz >> camera >> name))
      throw FileError(path, "line " + std::to_string(number), "expected IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME");
    if (!camera_index.count(camera))
      throw FileError(path, "line " + std::to_string(number), "camera " + std::to_string(camera) + " is not in cameras.txt");
    std::getline(in, line);  // POINTS2D: our keypoints are extracted anew
    ++number;
    BlockImage im;
    im.name = name;
    im.path = images_folder + "/" + name;
    im.camera = camera_index[camera];
    const Eigen::Matrix3d R = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
    im.pose = CameraPose::fromRotationAndTranslation(R, Eigen::Vector3d(tx, ty, tz) + R * shift);
    im.registered = true;
    im.prior.centre = im.pose.centre();
    im.prior.valid = false;
    block.images.push_back(std::move(im));
  }
  if (block.images.empty()) throw FileError(path, "", "the model has no image");
  return block;
}

}  // namespace volchange::registration
