#include <volchange/registration/synthetic_uav_block.h>

#include <volchange/common/error.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <limits>
#include <random>

namespace volchange::registration {

namespace {

std::uint32_t hash(std::int64_t x, std::int64_t y, std::uint32_t seed) {
  std::uint64_t h = static_cast<std::uint64_t>(x) * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint64_t>(y) * 0xC2B2AE3D27D4EB4Full ^
                    (static_cast<std::uint64_t>(seed) << 32 | seed) * 0x165667B19E3779F9ull;
  h ^= h >> 29;
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= h >> 32;
  return static_cast<std::uint32_t>(h);
}

double lattice(std::int64_t x, std::int64_t y, std::uint32_t seed) { return hash(x, y, seed) / 4294967295.0; }

// Value noise with a smooth (quintic) interpolation: blobs that SIFT finds at every octave, no aliasing
// as long as the finest wavelength spans a few pixels.
double valueNoise(double u, double v, std::uint32_t seed) {
  const double fu = std::floor(u), fv = std::floor(v);
  const auto x = static_cast<std::int64_t>(fu), y = static_cast<std::int64_t>(fv);
  auto fade = [](double t) { return t * t * t * (t * (t * 6 - 15) + 10); };
  const double a = fade(u - fu), b = fade(v - fv);
  const double v00 = lattice(x, y, seed), v10 = lattice(x + 1, y, seed), v01 = lattice(x, y + 1, seed),
               v11 = lattice(x + 1, y + 1, seed);
  return (v00 * (1 - a) + v10 * a) * (1 - b) + (v01 * (1 - a) + v11 * a) * b;
}

double texture(double u, double v, std::uint32_t seed) {
  double sum = 0.0, weight = 0.0, amplitude = 1.0, frequency = 1.0 / 2.4;  // wavelengths 2.4 m down to 0.3 m
  for (int octave = 0; octave < 4; ++octave) {
    sum += amplitude * valueNoise(u * frequency, v * frequency, seed + 101u * octave);
    weight += amplitude;
    amplitude *= 0.8;
    frequency *= 2.0;
  }
  const double t = sum / weight;
  return std::clamp(0.5 + 2.2 * (t - 0.5), 0.0, 1.0);
}

// Slab intersection with the box's surface; the face hit gives the texture plane.
bool hitBox(const SyntheticBox& box, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double* t_hit, int* axis) {
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  int entry_axis = -1;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (o[k] < box.min[k] || o[k] > box.max[k]) return false;
      continue;
    }
    double ta = (box.min[k] - o[k]) / d[k], tb = (box.max[k] - o[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    if (ta > t0) {
      t0 = ta;
      entry_axis = k;
    }
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  if (entry_axis < 0) return false;  // origin inside the box
  *t_hit = t0;
  *axis = entry_axis;
  return true;
}

}  // namespace

bool SyntheticBox::contains(const Eigen::Vector3d& p, double margin) const {
  return (p.array() >= min.array() - margin).all() && (p.array() <= max.array() + margin).all();
}

SyntheticScene SyntheticScene::demolition(const SyntheticSceneOptions& options, double removed_fraction,
                                          const Eigen::Vector3d& crate_offset) {
  SyntheticScene scene;
  scene.ground_half_size = options.ground_half_size;
  SyntheticBox building;
  building.min = options.building_min;
  building.max = options.building_max;
  building.max.x() -= removed_fraction * (options.building_max.x() - options.building_min.x());
  building.texture_seed = 11;
  if (building.max.x() > building.min.x() + 1e-9) scene.boxes.push_back(building);
  SyntheticBox part = removedPart(options, removed_fraction);
  if (!options.demolished_part_offset.isZero() && part.max.x() > part.min.x() + 1e-9) {
    part.min += options.demolished_part_offset;
    part.max += options.demolished_part_offset;
    part.texture_seed = building.texture_seed;
    part.texture_origin = options.demolished_part_offset;
    scene.boxes.push_back(part);
  }
  SyntheticBox crate;
  crate.min = options.crate_min + crate_offset;
  crate.max = options.crate_max + crate_offset;
  crate.texture_seed = 23;
  crate.texture_origin = crate.min;
  scene.boxes.push_back(crate);
  return scene;
}

SyntheticBox SyntheticScene::removedPart(const SyntheticSceneOptions& options, double removed_fraction) {
  SyntheticBox part;
  part.min = options.building_min;
  part.max = options.building_max;
  part.min.x() = options.building_max.x() - removed_fraction * (options.building_max.x() - options.building_min.x());
  return part;
}

bool SyntheticScene::intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double* t, double* intensity) const {
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector2d uv;
  std::uint32_t seed = 0;
  if (d.z() < 0.0) {
    const double tg = -o.z() / d.z();
    const Eigen::Vector3d p = o + tg * d;
    if (std::abs(p.x()) <= ground_half_size && std::abs(p.y()) <= ground_half_size) {
      best = tg;
      uv = p.head<2>();
      seed = ground_seed;
    }
  }
  for (const auto& box : boxes) {
    double tb;
    int axis;
    if (!hitBox(box, o, d, &tb, &axis) || tb >= best) continue;
    best = tb;
    const Eigen::Vector3d p = o + tb * d - box.texture_origin;
    // The face's two in-plane axes; each face orientation its own texture so that walls differ.
    uv = axis == 0 ? Eigen::Vector2d(p.y(), p.z()) : axis == 1 ? Eigen::Vector2d(p.x(), p.z()) : Eigen::Vector2d(p.x(), p.y());
    seed = box.texture_seed * 7u + static_cast<std::uint32_t>(axis) * 2u + (d[axis] > 0 ? 1u : 0u);
  }
  if (!std::isfinite(best)) return false;
  *t = best;
  *intensity = texture(uv.x(), uv.y(), seed);
  return true;
}

std::vector<Eigen::Vector2d> pixelRays(const CameraIntrinsics& camera, int supersampling) {
  const int w = camera.width, h = camera.height, s = std::max(1, supersampling);
  std::vector<cv::Point2d> pixels;
  pixels.reserve(static_cast<std::size_t>(w) * h * s * s);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int sy = 0; sy < s; ++sy)
        for (int sx = 0; sx < s; ++sx) pixels.emplace_back(x - 0.5 + (sx + 0.5) / s, y - 0.5 + (sy + 0.5) / s);
  const cv::Mat K = (cv::Mat_<double>(3, 3) << camera.params[CameraIntrinsics::kFocal], 0, camera.params[CameraIntrinsics::kCx],
                     0, camera.params[CameraIntrinsics::kFocal], camera.params[CameraIntrinsics::kCy], 0, 0, 1);
  const cv::Mat dist = (cv::Mat_<double>(5, 1) << camera.params[CameraIntrinsics::kK1], camera.params[CameraIntrinsics::kK2],
                        camera.params[CameraIntrinsics::kP1], camera.params[CameraIntrinsics::kP2],
                        camera.params[CameraIntrinsics::kK3]);
  std::vector<cv::Point2d> undistorted;
  cv::undistortPoints(pixels, undistorted, K, dist, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-12));
  std::vector<Eigen::Vector2d> rays(undistorted.size());
  for (std::size_t k = 0; k < rays.size(); ++k) rays[k] = Eigen::Vector2d(undistorted[k].x, undistorted[k].y);
  return rays;
}

cv::Mat SyntheticScene::render(const CameraIntrinsics& camera, const CameraPose& pose, int supersampling,
                               unsigned noise_seed) const {
  return render(camera, pixelRays(camera, supersampling), pose, supersampling, noise_seed);
}

cv::Mat SyntheticScene::render(const CameraIntrinsics& camera, const std::vector<Eigen::Vector2d>& rays,
                               const CameraPose& pose, int supersampling, unsigned noise_seed) const {
  const int w = camera.width, h = camera.height, s = std::max(1, supersampling);
  if (rays.size() != static_cast<std::size_t>(w) * h * s * s)
    throw Error("synthetic render: " + std::to_string(rays.size()) + " rays for a " + std::to_string(w) + " x " +
                std::to_string(h) + " image at " + std::to_string(s) + "^2 samples per pixel");
  const Eigen::Matrix3d Rt = pose.rotation().transpose();
  const Eigen::Vector3d c = pose.centre();
  cv::Mat image(h, w, CV_8UC3);
  std::mt19937 rng(noise_seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::size_t k = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double sum = 0.0;
      for (int j = 0; j < s * s; ++j, ++k) {
        const Eigen::Vector3d d = Rt * Eigen::Vector3d(rays[k].x(), rays[k].y(), 1.0);
        double t, intensity = 0.55;  // sky
        intersect(c, d, &t, &intensity);
        sum += intensity;
      }
      const int v = std::clamp(static_cast<int>(std::lround(20.0 + 215.0 * sum / (s * s) + noise(rng))), 0, 255);
      image.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>(v), static_cast<uchar>(v), static_cast<uchar>(v));
    }
  return image;
}

std::vector<SyntheticCamera> syntheticBlock(const SyntheticBlockOptions& options, int date_index) {
  std::mt19937 rng(1000u + static_cast<unsigned>(date_index) + 7919u * options.seed);
  std::uniform_real_distribution<double> jitter(-options.position_jitter_m, options.position_jitter_m);
  std::uniform_real_distribution<double> heading(-0.3, 0.3);
  CameraIntrinsics cam = CameraIntrinsics::fromFocal(options.width, options.height,
                                                     options.focal_px * (1.0 + 0.03 * date_index));
  cam.params[CameraIntrinsics::kCx] += 3.0 * date_index - 2.0;
  cam.params[CameraIntrinsics::kCy] -= 2.0 * date_index - 1.0;
  cam.params[CameraIntrinsics::kK1] = -0.06 + 0.025 * date_index;
  cam.params[CameraIntrinsics::kK2] = 0.015;
  cam.params[CameraIntrinsics::kP1] = 4e-4;
  cam.params[CameraIntrinsics::kP2] = -3e-4;
  std::vector<SyntheticCamera> out;
  for (int r = 0; r < options.rows; ++r)
    for (int c = 0; c < options.cols; ++c) {
      const Eigen::Vector3d station((c - 0.5 * (options.cols - 1)) * options.spacing_m + jitter(rng),
                                    (r - 0.5 * (options.rows - 1)) * options.spacing_m + jitter(rng),
                                    options.flying_height_m + jitter(rng));
      const Eigen::Vector3d target(station.x() * (1.0 - options.convergence), station.y() * (1.0 - options.convergence), 0.0);
      // Look-at with the image "up" along a slightly varying heading, like a pilot's.
      const Eigen::Vector3d z = (target - station).normalized();
      const double a = heading(rng) + (r % 2 ? M_PI : 0.0);
      Eigen::Vector3d up(std::sin(a), std::cos(a), 0.0);
      const Eigen::Vector3d x = up.cross(z).normalized();  // image right
      const Eigen::Vector3d y = z.cross(x);                // image down
      Eigen::Matrix3d R;
      R.row(0) = x.transpose();
      R.row(1) = y.transpose();
      R.row(2) = z.transpose();
      out.push_back({cam, CameraPose::fromRotationAndCentre(R, station)});
    }
  return out;
}

double syntheticGsd(const SyntheticBlockOptions& options) { return options.flying_height_m / options.focal_px; }

}  // namespace volchange::registration
