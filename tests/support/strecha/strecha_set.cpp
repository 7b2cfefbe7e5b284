#include "strecha/strecha_set.h"

#include <Eigen/Dense>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace volchange::strecha {

namespace fs = std::filesystem;
using registration::CameraIntrinsics;
using registration::CameraPose;

namespace {

Eigen::Matrix3d nearestRotation(const Eigen::Matrix3d& m) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

// The point nearest to every optical axis (least squares); z_i are the axes (unit), C_i the centres.
Eigen::Vector3d nearestToAxes(const std::vector<Eigen::Vector3d>& z, const std::vector<Eigen::Vector3d>& C) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < C.size(); ++i) {
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - z[i] * z[i].transpose();
    A += P;
    b += P * C[i];
  }
  return A.ldlt().solve(b);
}

struct RawCamera {
  Eigen::Matrix3d K, R;
  Eigen::Vector3d radial, C;
  int width = 0, height = 0;
};

RawCamera readCameraFile(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + ": cannot be opened (expected the true camera of the image)");
  RawCamera c;
  for (int i = 0; i < 9; ++i) in >> c.K(i / 3, i % 3);
  for (int i = 0; i < 3; ++i) in >> c.radial(i);
  for (int i = 0; i < 9; ++i) in >> c.R(i / 3, i % 3);
  for (int i = 0; i < 3; ++i) in >> c.C(i);
  in >> c.width >> c.height;
  if (!in || c.width <= 0 || c.height <= 0 || c.K(2, 2) != 1.0)
    throw std::runtime_error(path.string() + ": expected K (3 rows), radial distortion (1 row), R (3 rows), the centre C "
                                             "(1 row) and the image width and height");
  if ((c.R * c.R.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-3 || c.R.determinant() < 0.0)
    throw std::runtime_error(path.string() + ": the 3 x 3 matrix after the distortion row is not a rotation");
  return c;
}

// Smooth value noise on the unit lattice: hashed corner values, smoothstep-interpolated.
double latticeValue(std::int64_t ix, std::int64_t iy, std::uint32_t seed) {
  std::uint64_t h = static_cast<std::uint64_t>(ix) * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint64_t>(iy) * 0xC2B2AE3D27D4EB4Full ^
                    static_cast<std::uint64_t>(seed) * 0x165667B19E3779F9ull;
  h ^= h >> 33;
  h *= 0xFF51AFD7ED558CCDull;
  h ^= h >> 33;
  h *= 0xC4CEB9FE1A85EC53ull;
  h ^= h >> 33;
  return static_cast<double>(h >> 11) / static_cast<double>(1ull << 53);
}

double valueNoise(double x, double y, std::uint32_t seed) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy);
  const double tx = x - fx, ty = y - fy;
  const double sx = tx * tx * (3.0 - 2.0 * tx), sy = ty * ty * (3.0 - 2.0 * ty);
  const double a = latticeValue(ix, iy, seed), b = latticeValue(ix + 1, iy, seed);
  const double c = latticeValue(ix, iy + 1, seed), d = latticeValue(ix + 1, iy + 1, seed);
  return (a + (b - a) * sx) * (1.0 - sy) + (c + (d - c) * sx) * sy;
}

std::vector<std::string> listImages(const std::string& dir) {
  std::vector<std::string> names;
  if (!fs::is_directory(dir)) throw std::runtime_error(dir + ": not a folder (expected the set's images)");
  for (const auto& e : fs::directory_iterator(dir)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    if (e.is_regular_file() && (ext == ".jpg" || ext == ".jpeg" || ext == ".png")) names.push_back(e.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  if (names.empty()) throw std::runtime_error(dir + ": no .jpg / .png images");
  return names;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

}  // namespace

CameraIntrinsics TrueCamera::intrinsics() const {
  CameraIntrinsics c = CameraIntrinsics::fromFocal(width, height, 0.5 * (K(0, 0) + K(1, 1)));
  c.params[CameraIntrinsics::kCx] = K(0, 2);
  c.params[CameraIntrinsics::kCy] = K(1, 2);
  c.params[CameraIntrinsics::kK1] = radial(0);
  c.params[CameraIntrinsics::kK2] = radial(1);
  c.params[CameraIntrinsics::kK3] = radial(2);
  return c;
}

bool TrueCamera::project(const Eigen::Vector3d& X, Eigen::Vector2d* uv) const {
  const Eigen::Vector3d x = K * pose.toCamera(X);
  if (x.z() <= 0.0) return false;
  *uv = x.head<2>() / x.z();
  return true;
}

Eigen::Vector3d TrueCamera::ray(const Eigen::Vector2d& uv) const {
  const Eigen::Vector3d d = K.inverse() * Eigen::Vector3d(uv.x(), uv.y(), 1.0);
  return (pose.rotation().transpose() * d).normalized();
}

const TrueCamera& StrechaSet::camera(const std::string& image) const {
  for (const auto& c : cameras)
    if (c.name == image) return c;
  throw std::out_of_range(root + ": no true camera for image " + image);
}

std::vector<std::string> StrechaSet::imageNames() const {
  std::vector<std::string> names;
  for (const auto& c : cameras) names.push_back(c.name);
  return names;
}

double StrechaSet::focal() const {
  const std::string path = root + "/images/K.txt";
  std::ifstream in(path);
  Eigen::Matrix3d K;
  for (int i = 0; i < 9; ++i) in >> K(i / 3, i % 3);
  if (!in) throw std::runtime_error(path + ": expected the 3 x 3 intrinsic matrix");
  return 0.5 * (K(0, 0) + K(1, 1));
}

Eigen::Vector3d StrechaSet::axesMeetingPoint() const {
  std::vector<Eigen::Vector3d> z, C;
  for (const auto& c : cameras) {
    z.push_back(c.rotation().row(2).transpose());
    C.push_back(c.centre());
  }
  return nearestToAxes(z, C);
}

double StrechaSet::sceneDistance() const {
  const Eigen::Vector3d X = axesMeetingPoint();
  double sum = 0.0;
  for (const auto& c : cameras) sum += (X - c.centre()).norm();
  return cameras.empty() ? 0.0 : sum / static_cast<double>(cameras.size());
}

StrechaSet readStrechaSet(const std::string& dir) {
  StrechaSet set;
  set.root = dir;
  set.name = fs::path(dir).filename().string();
  if (set.name.empty()) set.name = fs::path(dir).parent_path().filename().string();
  std::vector<RawCamera> raw;
  const std::vector<std::string> names = listImages(dir + "/images");
  for (const auto& n : names) {
    raw.push_back(readCameraFile(fs::path(dir) / "gt_dense_cameras" / (n + ".camera")));
    set.orthonormality_error = std::max(
        set.orthonormality_error, (raw.back().R * raw.back().R.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff());
  }
  // Which way the rotation goes: the cameras all look at the scene, so their optical axes meet in front
  // of each of them when the rotation is read the right way round.
  auto frontCount = [&](bool transpose) {
    std::vector<Eigen::Vector3d> z, C;
    for (const auto& r : raw) {
      z.push_back((transpose ? r.R.transpose() : r.R).row(2).transpose());
      C.push_back(r.C);
    }
    const Eigen::Vector3d X = nearestToAxes(z, C);
    int front = 0;
    for (size_t i = 0; i < raw.size(); ++i) front += z[i].dot(X - C[i]) > 0.0 ? 1 : 0;
    return front;
  };
  set.rotation_was_transposed = frontCount(true) >= frontCount(false);
  for (size_t i = 0; i < raw.size(); ++i) {
    TrueCamera c;
    c.name = names[i];
    c.K = raw[i].K;
    c.radial = raw[i].radial;
    c.width = raw[i].width;
    c.height = raw[i].height;
    // Six digits leave the rotations orthonormal to ~1e-6: the nearest rotation is the truth.
    c.pose = CameraPose::fromRotationAndCentre(nearestRotation(set.rotation_was_transposed ? raw[i].R.transpose() : raw[i].R),
                                               raw[i].C);
    set.cameras.push_back(c);
  }
  return set;
}

Split parseSplit(const std::string& text) {
  if (text == "even-odd") return Split::EvenOdd;
  if (text == "halves") return Split::Halves;
  throw std::invalid_argument("the split must be even-odd or halves, not '" + text + "'");
}

const char* splitName(Split split) { return split == Split::EvenOdd ? "even-odd" : "halves"; }

std::array<std::vector<std::string>, 2> splitDates(const StrechaSet& set, Split split) {
  std::array<std::vector<std::string>, 2> dates;
  const size_t n = set.cameras.size();
  for (size_t k = 0; k < n; ++k) {
    const bool first = split == Split::EvenOdd ? k % 2 == 0 : k < (n + 1) / 2;
    dates[first ? 0 : 1].push_back(set.cameras[k].name);
  }
  return dates;
}

registration::DateInput dateInput(const StrechaSet& set, const std::vector<std::string>& images, const std::string& date_name,
                                  double prior_sigma_m, double focal_prior_px, std::mt19937* rng, const std::string& image_dir) {
  std::normal_distribution<double> noise(0.0, prior_sigma_m);
  registration::DateInput d;
  d.name = date_name;
  for (const auto& n : images) {
    registration::ImageInput in;
    in.path = image_dir.empty() ? set.imagePath(n) : image_dir + "/" + n;
    in.name = n;
    const Eigen::Vector3d centre = set.camera(n).centre();
    // Three draws in order, whatever the compiler's argument evaluation order.
    const double dx = noise(*rng), dy = noise(*rng), dz = noise(*rng);
    in.prior.centre = centre + Eigen::Vector3d(dx, dy, dz);
    in.prior.sigma_m = prior_sigma_m;
    in.prior.valid = true;
    in.focal_px = focal_prior_px;
    d.images.push_back(in);
  }
  return d;
}

std::array<Eigen::Vector3d, 4> PlanarFace::corners() const {
  return {origin, origin + width * u, origin + width * u + height * v, origin + height * v};
}

bool PlanarFace::intersect(const Eigen::Vector3d& from, const Eigen::Vector3d& dir, double* distance, Eigen::Vector2d* st) const {
  const Eigen::Vector3d n = normal();
  const double denom = n.dot(dir);
  if (std::abs(denom) < 1e-12) return false;
  const double t = n.dot(origin - from) / denom;
  if (t <= 0.0) return false;
  const Eigen::Vector3d p = from + t * dir - origin;
  const double s = p.dot(u), q = p.dot(v);
  if (s < 0.0 || s > width || q < 0.0 || q > height) return false;
  *distance = t;
  *st = {s, q};
  return true;
}

double PlanarFace::distance(const Eigen::Vector3d& X) const {
  const Eigen::Vector3d p = X - origin;
  const double s = std::clamp(p.dot(u), 0.0, width), q = std::clamp(p.dot(v), 0.0, height);
  return (X - (origin + s * u + q * v)).norm();
}

cv::Vec3b PlanarFace::colour(const Eigen::Vector2d& st) const {
  const double base = cell;
  cv::Vec3b out;
  for (int ch = 0; ch < 3; ++ch) {
    double sum = 0.0, weight = 0.0, amplitude = 1.0, cell = base;
    for (int octave = 0; octave < 5; ++octave) {
      sum += amplitude * valueNoise(st.x() / cell, st.y() / cell, seed * 7919u + static_cast<unsigned>(ch * 5 + octave));
      weight += amplitude;
      amplitude *= 0.75;
      cell *= 0.5;
    }
    // The sum of octaves huddles about 0.5: stretched back to most of the range.
    const double value = std::clamp(0.5 + 2.2 * (sum / weight - 0.5), 0.0, 1.0);
    out[ch] = static_cast<unsigned char>(std::lround(20.0 + 215.0 * value));
  }
  return out;
}

double PlanarObject::distance(const Eigen::Vector3d& X) const {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& f : faces) best = std::min(best, f.distance(X));
  return best;
}

double PlanarObject::volume() const {
  if (faces.size() < 5) return 0.0;
  // front (width x height) and a side (depth x height)
  return faces[0].width * faces[0].height * faces[2].width;
}

namespace {

// The box of front width w: front, back, left, right, top (the face towards the images' top).
PlanarObject boxFaces(const Eigen::Vector3d& centre, const Eigen::Vector3d& u, const Eigen::Vector3d& v,
                      const Eigen::Vector3d& z, double w, bool wall_only, unsigned seed) {
  const double h = 0.75 * w, depth = 0.5 * w;
  const Eigen::Vector3d o = centre - 0.5 * w * u - 0.5 * h * v - 0.5 * depth * z;
  const double cell = w / 6.0;  // one texture scale on every face
  PlanarObject box;
  box.faces.push_back({o, u, v, w, h, seed, cell});
  if (wall_only) return box;
  box.faces.push_back({o + depth * z, u, v, w, h, seed + 1, cell});
  box.faces.push_back({o, z, v, depth, h, seed + 2, cell});
  box.faces.push_back({o + w * u, z, v, depth, h, seed + 3, cell});
  box.faces.push_back({o, u, z, w, depth, seed + 4, cell});
  return box;
}

double coverageAtLowResolution(const TrueCamera& cam, const PlanarObject& object) {
  cv::Mat small(std::max(1, cam.height / 16), std::max(1, cam.width / 16), CV_8UC3, cv::Scalar::all(0));
  return paintObject(cam, object, &small);
}

PlanarObject placeInFront(const StrechaSet& set, const std::vector<std::string>& images, double coverage, double depth_fraction,
                          bool wall_only, unsigned seed) {
  if (images.empty()) throw std::invalid_argument("placing an object needs the images it is to be seen in");
  if (!(coverage > 0.0 && coverage < 1.0) || !(depth_fraction > 0.0 && depth_fraction < 1.0))
    throw std::invalid_argument("the coverage and the depth fraction must lie in (0, 1)");
  std::vector<Eigen::Vector3d> zs, cs;
  Eigen::Vector3d z = Eigen::Vector3d::Zero(), x = Eigen::Vector3d::Zero(), c = Eigen::Vector3d::Zero();
  for (const auto& n : images) {
    const TrueCamera& cam = set.camera(n);
    zs.push_back(cam.rotation().row(2).transpose());
    cs.push_back(cam.centre());
    z += zs.back();
    x += cam.rotation().row(0).transpose();
    c += cam.centre() / static_cast<double>(images.size());
  }
  z.normalize();
  const Eigen::Vector3d u = (x - x.dot(z) * z).normalized(), v = z.cross(u);
  // Where the axes meet (all the set's cameras when these few are nearly parallel: a single image).
  const Eigen::Vector3d scene = images.size() >= 2 ? nearestToAxes(zs, cs) : set.axesMeetingPoint();
  const double along = std::max(0.5, (scene - c).dot(z));
  const Eigen::Vector3d centre = c + depth_fraction * along * z;
  const TrueCamera& first = set.camera(images.front());
  const double f = 0.5 * (first.K(0, 0) + first.K(1, 1)), d = depth_fraction * along;
  double w = std::sqrt(coverage * first.width * first.height / 0.75) * d / f;
  for (int round = 0; round < 4; ++round) {
    const PlanarObject box = boxFaces(centre, u, v, z, w, wall_only, seed);
    std::vector<double> cover;
    for (const auto& n : images) cover.push_back(coverageAtLowResolution(set.camera(n), box));
    const double m = median(cover);
    if (m <= 0.0) break;
    w *= std::sqrt(coverage / m);
  }
  return boxFaces(centre, u, v, z, w, wall_only, seed);
}

}  // namespace

PlanarObject boxInFrontOfScene(const StrechaSet& set, const std::vector<std::string>& images, double coverage,
                               double depth_fraction, unsigned seed) {
  return placeInFront(set, images, coverage, depth_fraction, false, seed);
}

PlanarObject wallInFrontOfScene(const StrechaSet& set, const std::vector<std::string>& images, double coverage,
                                double depth_fraction, unsigned seed) {
  return placeInFront(set, images, coverage, depth_fraction, true, seed);
}

double paintObject(const TrueCamera& camera, const PlanarObject& object, cv::Mat* image, cv::Mat* mask) {
  if (image == nullptr || image->empty() || image->type() != CV_8UC3)
    throw std::invalid_argument("paintObject needs a BGR image (CV_8UC3)");
  const double sx = static_cast<double>(image->cols) / camera.width, sy = static_cast<double>(image->rows) / camera.height;
  if (mask != nullptr) *mask = cv::Mat::zeros(image->size(), CV_8U);
  // Only the pixels within the projected corners can be hit (the whole image when one is behind).
  int x0 = 0, y0 = 0, x1 = image->cols - 1, y1 = image->rows - 1;
  {
    double lx = 1e18, ly = 1e18, hx = -1e18, hy = -1e18;
    bool all_in_front = true;
    for (const auto& f : object.faces)
      for (const auto& X : f.corners()) {
        Eigen::Vector2d uv;
        if (!camera.project(X, &uv)) {
          all_in_front = false;
          continue;
        }
        lx = std::min(lx, (uv.x() + 0.5) * sx - 0.5);
        hx = std::max(hx, (uv.x() + 0.5) * sx - 0.5);
        ly = std::min(ly, (uv.y() + 0.5) * sy - 0.5);
        hy = std::max(hy, (uv.y() + 0.5) * sy - 0.5);
      }
    if (all_in_front) {
      x0 = std::max(x0, static_cast<int>(std::floor(lx)));
      y0 = std::max(y0, static_cast<int>(std::floor(ly)));
      x1 = std::min(x1, static_cast<int>(std::ceil(hx)));
      y1 = std::min(y1, static_cast<int>(std::ceil(hy)));
    }
  }
  const Eigen::Matrix3d to_world = camera.rotation().transpose() * camera.K.inverse();
  const Eigen::Vector3d from = camera.centre();
  long hits_total = 0;
  for (int y = y0; y <= y1; ++y) {
    cv::Vec3b* row = image->ptr<cv::Vec3b>(y);
    for (int x = x0; x <= x1; ++x) {
      double acc[3] = {0.0, 0.0, 0.0};
      int hits = 0;
      for (int sample = 0; sample < 4; ++sample) {
        // Samples at +-1/4 pixel about the pixel's centre, taken to the camera's original pixels.
        const double px = (x - 0.25 + 0.5 * (sample % 2) + 0.5) / sx - 0.5;
        const double py = (y - 0.25 + 0.5 * (sample / 2) + 0.5) / sy - 0.5;
        const Eigen::Vector3d dir = (to_world * Eigen::Vector3d(px, py, 1.0)).normalized();
        double best = std::numeric_limits<double>::infinity();
        const PlanarFace* face = nullptr;
        Eigen::Vector2d st, best_st;
        for (const auto& f : object.faces) {
          double t;
          if (f.intersect(from, dir, &t, &st) && t < best) {
            best = t;
            best_st = st;
            face = &f;
          }
        }
        const cv::Vec3b c = face != nullptr ? face->colour(best_st) : row[x];
        for (int ch = 0; ch < 3; ++ch) acc[ch] += c[ch];
        hits += face != nullptr ? 1 : 0;
      }
      if (hits == 0) continue;
      for (int ch = 0; ch < 3; ++ch) row[x][ch] = static_cast<unsigned char>(std::lround(acc[ch] / 4.0));
      hits_total += hits;
      if (mask != nullptr && hits >= 2) mask->at<unsigned char>(y, x) = 255;
    }
  }
  return static_cast<double>(hits_total) / (4.0 * image->rows * image->cols);
}

RenderedImages renderObjectIntoImages(const StrechaSet& set, const PlanarObject& object, const std::vector<std::string>& images,
                                      const std::string& out_dir) {
  RenderedImages out;
  out.image_dir = out_dir;
  out.object = object;
  const fs::path partial = out_dir + ".partial";
  fs::remove_all(partial);
  fs::create_directories(partial);
  for (const auto& cam : set.cameras) {
    const fs::path source = fs::absolute(set.imagePath(cam.name));
    const bool chosen = std::find(images.begin(), images.end(), cam.name) != images.end();
    if (chosen) {
      cv::Mat image = cv::imread(source.string(), cv::IMREAD_COLOR);
      if (image.empty()) throw std::runtime_error(source.string() + ": cannot be read as an image");
      const double covered = paintObject(cam, object, &image);
      if (covered > 0.0) {
        out.coverage[cam.name] = covered;
        out.painted.push_back(cam.name);
        const std::string target = (partial / cam.name).string();
        if (!cv::imwrite(target, image, {cv::IMWRITE_JPEG_QUALITY, 95}))
          throw std::runtime_error(target + ": cannot be written");
        continue;
      }
    }
    fs::create_symlink(source, partial / cam.name);
  }
  fs::remove_all(out_dir);
  fs::rename(partial, out_dir);
  return out;
}

}  // namespace volchange::strecha
