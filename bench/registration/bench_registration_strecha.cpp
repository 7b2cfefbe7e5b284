// A Strecha set (fountain-P11, Herz-Jesus-P8, Herz-Jesus-P25, entry-P10) split into two "dates", priors =
// true centres + Gaussian noise, focal prior a few percent off the truth; both dates registered by
// volchange (date 2 against date 1 held fixed) and by Debian's COLMAP 3.8 with the same protocol (date 1
// by its mapper, then the mapper on all images with date 1's fixed, each date's camera self-calibrated from
// the same focal prior), both measured against the true cameras.
//
//   bench_registration_strecha SHARED/data/strecha/SET [--work DIR] [--split even-odd|halves]
//       [--max-image-size N] [--focal-error F] [--prior-sigma M] [--seed N] [--threads N]
//       [--colmap run|skip|reuse] [--strategy progressive|joint] [--calibration test|refine-pp|test-pp|centre|free|no-radial|fixed]
//       [--principal-point truth|centre] [--calibration-sharing auto|shared|per-date] [--reuse-ours]
//       [--object none|box|wall] [--object-coverage F] [--object-depth F]
//       [--loss-scale-px F] [--final-max-error-px F] [--loss huber|soft-l1|colmap] [--final-loss huber|squared] [--function-tolerance F]
//       [--max-features N]
//
// --max-image-size 0 is volchange's own default rule (a date within Options::full_size_pixels is measured at
// its original size) and COLMAP's default (3200 px); otherwise both work at that long side. --focal-error is
// the focal prior's relative error (+0.025: 2.5% long). The last line, "TABLE", is one row of the issue's
// table: images registered per date, date-2 median centre error after a similarity fitted on date 1's
// centres alone, worst date-2 camera over that median, self-calibrated focal errors, wall seconds and CPU
// seconds (user + system: ours in this process, COLMAP's commands as children; each COLMAP command's CPU is
// printed after it), then the CPU ratio volchange / COLMAP when both ran.
//
// The joint strategy (both dates in one adjustment, as COLMAP's mapper has them) tells how much of a
// difference to COLMAP comes from holding date 1 fixed at its own error. --calibration is how k1 k2, the
// principal point and p1 p2 are treated: the library's default (test: the principal point held at the given
// point, k1 k2 and p1 p2 each tested for significance), the principal point refined and tested as well
// (refine-pp, the default before), p1 p2 held (test-pp), principal point and p1 p2 held at the given point
// and zero (centre), all refined (free), k1 k2 held at zero and the rest tested (no-radial; the Strecha
// images are published undistorted), or every intrinsic held at its start (fixed: with --focal-error 0,
// the true camera bar its 0.17% fx / fy difference, to part the calibration's error from the poses').
// --principal-point is what both programs are told of the principal point: K's (truth, the default: a
// calibrated camera) or the image centre (centre: a focal length alone, as EXIF gives it); both hold it
// (COLMAP's default and ours). --calibration-sharing is Options::calibration_sharing: date 2 adjusted with
// date 1's calibration unless its own is clearly better (auto, the default), always (shared), or each date
// self-calibrated (per-date).
// --reuse-ours evaluates the model an earlier run wrote to WORKDIR. --object paints a textured box (or wall)
// into the date-2 images through the true cameras, in front of the scene (tests/support/strecha): a new
// structure of date 2, covering about --object-coverage of each image (default 0.25), at --object-depth of
// the way from the cameras to the scene (default 0.5); both programs are given the painted images.
//
// Two protocols put date 1 on the truth, both applied alike to ours and to COLMAP's:
//  - centres: the similarity from the date-1 camera centres alone (the issue's protocol). Herz-Jesus-P8 has
//    4 date-1 centres within a few decimetres of a line: the rotation about that line rests on those
//    decimetres, and every date-2 camera inherits its error.
//  - centres+orientations: the same similarity with the date-1 orientations in the fit as well, each
//    orientation residual weighed as the displacement it causes at the scene (the mean distance from the
//    cameras to where their optical axes meet).
// Each date-2 rotation error is split into the rotation all of them share (their chordal mean, with its
// component about the date-1 line of centres) and the rest; the date-1 cameras' own error is given too.
// "volchange's date 2 on COLMAP's date 1" parts the gap between the two medians: ours' date 2 carried onto
// COLMAP's model through date 1 (orientations and centres) and measured through COLMAP's centres-only fit.
// "resolution of the centres-only fit" is how far date 1's own scatter about the truth moves the date-2
// cameras through the fitted similarity, at 1 sigma (protocolResolution).
//
// Ablations of the library's defaults (0 or absent: the default): --loss-scale-px (the bundle
// adjustments' Huber scale), --loss (every adjustment's: Huber, soft-L1, or COLMAP's: soft-L1 in the local
// adjustments, plain squares in the global ones), --final-max-error-px (the final rounds' reprojection
// filter), --final-loss (the final rounds' loss: the bundle adjustments', or plain squares),
// --function-tolerance (Ceres's relative cost change to stop at), --max-features (per image).

#include <volchange/registration/colmap_text.h>
#include <volchange/registration/progressive_implicit_registration.h>
#include <volchange/registration/similarity_datum.h>

#include <strecha/strecha_set.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <random>

namespace fs = std::filesystem;
using namespace volchange::registration;
using volchange::strecha::StrechaSet;
using volchange::strecha::TrueCamera;
using volchange::strecha::nearestRotation;

namespace {

enum class Protocol { Centres, CentresAndOrientations };

const char* protocolName(Protocol p) { return p == Protocol::Centres ? "centres" : "centres+orientations"; }

struct Errors {
  double median_centre_m = -1.0;
  double median_rotation_deg = -1.0;
  /// The rotation of each image relative to its nearest date-1 image against the true one: free of the
  /// similarity's rotation.
  double median_relative_rotation_deg = -1.0;
  /// The rotation error all date-2 cameras share (their chordal mean), its rotation vector's component
  /// about the date-1 line of centres, and the median of what is left per camera.
  double common_rotation_deg = -1.0, common_about_line_deg = 0.0, median_residual_rotation_deg = -1.0;
  double date1_median_rotation_deg = -1.0, date1_common_rotation_deg = -1.0;
  double date1_centre_rmse_m = -1.0;  ///< the date-1 centres' residual after the similarity
  /// Its part across the date-1 line of centres: what turns the similarity about the line.
  double date1_centre_across_rmse_m = -1.0;
  int registered = 0;
  struct PerImage {
    double centre_m, rotation_deg, relative_rotation_deg, residual_rotation_deg;
  };
  /// Per evaluated image: a median over 4-5 cameras moves with any one of them.
  std::map<std::string, PerImage> per_image;
  /// Per date-1 image: its centre's residual after the fit across the line (what turns the fit about it),
  /// in the plane of the line and the cameras' mean optical axis and normal to it, and its orientation's
  /// error about the line; with the date-1 orientations' common error about the line. Which images
  /// carry the roll the date-2 cameras inherit.
  struct Date1Image {
    double across_in_m, across_out_m, about_line_deg;
  };
  std::map<std::string, Date1Image> date1_per_image;
  double date1_common_about_line_deg = 0.0;
};

double median(std::vector<double> v) {
  if (v.empty()) return -1.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Maximises the centres' fit plus lever^2 times the orientations' (chordal, ~ angle^2 / 2 each): an
// orientation error of a radian moves the scene by lever metres. Scale and rotation alternate from the
// centres-only fit; five rounds change nothing below 1e-9.
Similarity fitWithOrientations(const std::vector<Eigen::Vector3d>& from, const std::vector<Eigen::Vector3d>& to,
                               const std::vector<Eigen::Matrix3d>& R_from, const std::vector<Eigen::Matrix3d>& R_to,
                               double lever_m) {
  Similarity s = estimateSimilarity(from, to);
  Eigen::Vector3d cf = Eigen::Vector3d::Zero(), ct = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < from.size(); ++i) {
    cf += from[i] / static_cast<double>(from.size());
    ct += to[i] / static_cast<double>(to.size());
  }
  for (int round = 0; round < 5; ++round) {
    Eigen::Matrix3d K = Eigen::Matrix3d::Zero();
    double spread = 0.0;
    for (size_t i = 0; i < from.size(); ++i) {
      K += s.scale * (to[i] - ct) * (from[i] - cf).transpose() + 0.5 * lever_m * lever_m * R_to[i].transpose() * R_from[i];
      spread += (from[i] - cf).squaredNorm();
    }
    s.rotation = nearestRotation(K);
    double cross = 0.0;
    for (size_t i = 0; i < from.size(); ++i) cross += (to[i] - ct).dot(s.rotation * (from[i] - cf));
    s.scale = cross / spread;
  }
  s.translation = ct - s.scale * s.rotation * cf;
  return s;
}

// The positions' covariance, solved: eigenvector 2 is their line, the eigenvalues their spreads.
Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> spreadOf(const std::vector<Eigen::Vector3d>& positions) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : positions) mean += p / static_cast<double>(positions.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : positions) cov += (p - mean) * (p - mean).transpose() / static_cast<double>(positions.size());
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov);
}

Eigen::Vector3d rotationVector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

// Aligns the images named in `reference` to the truth, then measures the images named in `evaluated`.
Errors evaluate(const std::map<std::string, CameraPose>& poses, const StrechaSet& truth,
                const std::vector<std::string>& reference, const std::vector<std::string>& evaluated, Protocol protocol,
                double lever_m) {
  std::vector<Eigen::Vector3d> from, to;
  std::vector<Eigen::Matrix3d> R_from, R_to;
  for (const auto& n : reference)
    if (poses.count(n)) {
      from.push_back(poses.at(n).centre());
      to.push_back(truth.camera(n).centre());
      R_from.push_back(poses.at(n).rotation());
      R_to.push_back(truth.camera(n).rotation());
    }
  Errors e;
  if (from.size() < 3) return e;
  const Similarity s = protocol == Protocol::Centres ? estimateSimilarity(from, to)
                                                     : fitWithOrientations(from, to, R_from, R_to, lever_m);
  // The world-frame error of a camera: identity when right, the same rotation for all when the datum is off.
  auto worldError = [&](const std::string& n) {
    return Eigen::Matrix3d(truth.camera(n).rotation().transpose() * poses.at(n).rotation() * s.rotation.transpose());
  };
  auto commonOf = [&](const std::vector<std::string>& names) {
    Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
    for (const auto& n : names)
      if (poses.count(n)) sum += worldError(n);
    return nearestRotation(sum);
  };
  double sq = 0.0, sq_across = 0.0;
  std::vector<double> r1;
  const Eigen::Vector3d line = spreadOf(to).eigenvectors().col(2);
  for (size_t i = 0; i < from.size(); ++i) {
    const Eigen::Vector3d r = s.apply(from[i]) - to[i];
    sq += r.squaredNorm();
    sq_across += (r - r.dot(line) * line).squaredNorm();
  }
  for (const auto& n : reference)
    if (poses.count(n)) r1.push_back(rotationAngleDegrees(worldError(n), Eigen::Matrix3d::Identity()));
  e.date1_centre_rmse_m = std::sqrt(sq / static_cast<double>(from.size()));
  e.date1_centre_across_rmse_m = std::sqrt(sq_across / static_cast<double>(from.size()));
  e.date1_median_rotation_deg = median(r1);
  e.date1_common_rotation_deg = rotationAngleDegrees(commonOf(reference), Eigen::Matrix3d::Identity());
  e.date1_common_about_line_deg = rotationVector(commonOf(reference)).dot(line) * 180.0 / M_PI;
  {
    // "in": across the line within the plane of the line and the mean viewing direction (towards or
    // away from the scene); "out": normal to that plane.
    Eigen::Vector3d axis = Eigen::Vector3d::Zero();
    for (const auto& n : reference) axis += truth.camera(n).rotation().row(2).transpose();
    const Eigen::Vector3d in = (axis - axis.dot(line) * line).normalized(), out = line.cross(in);
    std::size_t k = 0;
    for (const auto& n : reference) {
      if (!poses.count(n)) continue;
      const Eigen::Vector3d r = s.apply(from[k]) - to[k];
      ++k;
      e.date1_per_image[n] = {r.dot(in), r.dot(out), rotationVector(worldError(n)).dot(line) * 180.0 / M_PI};
    }
  }

  const Eigen::Matrix3d common = commonOf(evaluated);
  e.common_rotation_deg = rotationAngleDegrees(common, Eigen::Matrix3d::Identity());
  e.common_about_line_deg = rotationVector(common).dot(line) * 180.0 / M_PI;
  std::vector<double> c, r, rr, rest;
  for (const auto& n : evaluated) {
    if (!poses.count(n)) continue;
    c.push_back((s.apply(poses.at(n).centre()) - truth.camera(n).centre()).norm());
    r.push_back(rotationAngleDegrees(worldError(n), Eigen::Matrix3d::Identity()));
    rest.push_back(rotationAngleDegrees(worldError(n), common));
    std::string nearest;
    for (const auto& m : reference)
      if (poses.count(m) && (nearest.empty() || (truth.camera(m).centre() - truth.camera(n).centre()).norm() <
                                                    (truth.camera(nearest).centre() - truth.camera(n).centre()).norm()))
        nearest = m;
    rr.push_back(rotationAngleDegrees(poses.at(n).rotation() * poses.at(nearest).rotation().transpose(),
                                      truth.camera(n).rotation() * truth.camera(nearest).rotation().transpose()));
    e.per_image[n] = {c.back(), r.back(), rr.back(), rest.back()};
  }
  e.median_centre_m = median(c);
  e.median_rotation_deg = median(r);
  e.median_relative_rotation_deg = median(rr);
  e.median_residual_rotation_deg = median(rest);
  e.registered = static_cast<int>(c.size());
  return e;
}

// Ours' date 2 as it would be measured with COLMAP's date 1 under it: ours is carried onto COLMAP's model
// through date 1 (the rotation from the date-1 orientations, scale and shift from the date-1 centres), then
// COLMAP's centres-only similarity puts both on the truth. Near COLMAP's own median, the difference is date
// 1's (its centres against its orientations); far from it, ours' date 2 is placed differently on date 1.
double medianThroughOtherDate1(const std::map<std::string, CameraPose>& ours, const std::map<std::string, CameraPose>& other,
                               const StrechaSet& truth, const std::vector<std::string>& date1,
                               const std::vector<std::string>& date2) {
  std::vector<std::string> common;
  for (const auto& n : date1)
    if (ours.count(n) && other.count(n)) common.push_back(n);
  if (common.size() < 3) return -1.0;
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();  // world-to-camera: R_ours = R_other * X
  Eigen::Vector3d mo = Eigen::Vector3d::Zero(), mc = Eigen::Vector3d::Zero();
  for (const auto& n : common) {
    sum += other.at(n).rotation().transpose() * ours.at(n).rotation();
    mo += ours.at(n).centre() / static_cast<double>(common.size());
    mc += other.at(n).centre() / static_cast<double>(common.size());
  }
  const Eigen::Matrix3d X = nearestRotation(sum);
  double cross = 0.0, spread = 0.0;
  std::vector<Eigen::Vector3d> from, to;
  for (const auto& n : common) {
    const Eigen::Vector3d a = X * (ours.at(n).centre() - mo);
    cross += a.dot(other.at(n).centre() - mc);
    spread += a.squaredNorm();
    from.push_back(other.at(n).centre());
    to.push_back(truth.camera(n).centre());
  }
  const double scale = cross / spread;
  const Similarity onto_truth = estimateSimilarity(from, to);
  std::vector<double> errors;
  for (const auto& n : date2)
    if (ours.count(n))
      errors.push_back((onto_truth.apply(scale * X * (ours.at(n).centre() - mo) + mc) - truth.camera(n).centre()).norm());
  return median(errors);
}

// The resolution of the centres-only protocol for one model: its date-1 centres' residuals about the
// truth after the fit, taken as isotropic noise (sigma per coordinate over 3n - 7 degrees of freedom),
// propagated through the fitted similarity (linearised: shift, small rotation, scale about the date-1
// centroid) to the true date-2 centres; the median of their 1-sigma displacements is how far the date-2
// median can move from date 1's scatter alone. The scatter on the Strecha sets is mostly shared by
// volchange and COLMAP (the truth's own or the images'), so two medians closer than this do not tell the
// programs apart.
struct ProtocolResolution {
  double sigma_m = -1.0, date2_sigma_m = -1.0;
};

ProtocolResolution protocolResolution(const std::map<std::string, CameraPose>& poses, const StrechaSet& truth,
                                      const std::vector<std::string>& date1, const std::vector<std::string>& date2) {
  std::vector<Eigen::Vector3d> from, to;
  for (const auto& n : date1)
    if (poses.count(n)) {
      from.push_back(poses.at(n).centre());
      to.push_back(truth.camera(n).centre());
    }
  ProtocolResolution r;
  const int n = static_cast<int>(from.size());
  if (3 * n <= 7) return r;
  const Similarity s = estimateSimilarity(from, to);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& t : to) mean += t / static_cast<double>(n);
  // d(x) = shift + omega x (x - mean) + scale_change (x - mean)
  auto jacobian = [&](const Eigen::Vector3d& x) {
    Eigen::Matrix<double, 3, 7> J;
    const Eigen::Vector3d d = x - mean;
    J.block<3, 3>(0, 0).setIdentity();
    J.block<3, 3>(0, 3) << 0, d.z(), -d.y(), -d.z(), 0, d.x(), d.y(), -d.x(), 0;
    J.col(6) = d;
    return J;
  };
  Eigen::Matrix<double, 7, 7> normal = Eigen::Matrix<double, 7, 7>::Zero();
  double sq = 0.0;
  for (int i = 0; i < n; ++i) {
    const auto J = jacobian(to[i]);
    normal += J.transpose() * J;
    sq += (s.apply(from[i]) - to[i]).squaredNorm();
  }
  r.sigma_m = std::sqrt(sq / (3.0 * n - 7.0));
  const Eigen::Matrix<double, 7, 7> cov = r.sigma_m * r.sigma_m * normal.inverse();
  std::vector<double> shift;
  for (const auto& m : date2) {
    const auto J = jacobian(truth.camera(m).centre());
    shift.push_back(std::sqrt((J * cov * J.transpose()).trace()));
  }
  r.date2_sigma_m = median(shift);
  return r;
}


// User + system CPU seconds of this process (RUSAGE_SELF: ours, every thread) or of its waited-for children
// (RUSAGE_CHILDREN: COLMAP's commands). The machine is shared: CPU, not wall, compares the two programs.
double cpuSeconds(int who) {
  rusage u{};
  getrusage(who, &u);
  auto s = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return s(u.ru_utime) + s(u.ru_stime);
}

// Runs one COLMAP command and prints its CPU seconds (user + system), so that each stage's share is seen.
int run(const std::string& command) {
  std::printf("$ %s\n", command.c_str());
  std::fflush(stdout);
  const double before = cpuSeconds(RUSAGE_CHILDREN);
  const int status = std::system(command.c_str());
  std::printf("  cpu %.1f s\n", cpuSeconds(RUSAGE_CHILDREN) - before);
  std::fflush(stdout);
  return status;
}

struct Args {
  std::string set, work, split = "even-odd", colmap = "run", strategy = "progressive", calibration = "test", object = "none",
              principal_point = "truth";
  int max_size = 0, seed = 7, threads = 2;
  double focal_error = 0.025, prior_sigma = 0.3, object_coverage = 0.25, object_depth = 0.5;
  std::string calibration_sharing = "auto";
  bool reuse_ours = false;
  // 0: the library's default.
  double loss_scale_px = 0.0, final_max_error_px = 0.0, function_tolerance = -1.0;
  int max_features = 0;
  std::string final_loss = "huber", loss = "huber";
};

bool parseArgs(int argc, char** argv, Args* a) {
  if (argc < 2) return false;
  a->set = argv[1];
  for (int i = 2; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "--reuse-ours") {
      a->reuse_ours = true;
      continue;
    }
    if (i + 1 >= argc) return false;
    const std::string v = argv[++i];
    if (k == "--work") a->work = v;
    else if (k == "--split") a->split = v;
    else if (k == "--max-image-size") a->max_size = std::atoi(v.c_str());
    else if (k == "--focal-error") a->focal_error = std::atof(v.c_str());
    else if (k == "--prior-sigma") a->prior_sigma = std::atof(v.c_str());
    else if (k == "--seed") a->seed = std::atoi(v.c_str());
    else if (k == "--threads") a->threads = std::max(1, std::atoi(v.c_str()));
    else if (k == "--colmap") a->colmap = v;
    else if (k == "--strategy") a->strategy = v;
    else if (k == "--calibration") a->calibration = v;
    else if (k == "--calibration-sharing") a->calibration_sharing = v;
    else if (k == "--object") a->object = v;
    else if (k == "--principal-point") a->principal_point = v;
    else if (k == "--object-coverage") a->object_coverage = std::atof(v.c_str());
    else if (k == "--object-depth") a->object_depth = std::atof(v.c_str());
    else if (k == "--loss-scale-px") a->loss_scale_px = std::atof(v.c_str());
    else if (k == "--final-max-error-px") a->final_max_error_px = std::atof(v.c_str());
    else if (k == "--function-tolerance") a->function_tolerance = std::atof(v.c_str());
    else if (k == "--max-features") a->max_features = std::atoi(v.c_str());
    else if (k == "--final-loss") a->final_loss = v;
    else if (k == "--loss") a->loss = v;
    else return false;
  }
  return (a->split == "even-odd" || a->split == "halves") &&
         (a->colmap == "run" || a->colmap == "skip" || a->colmap == "reuse") &&
         (a->strategy == "progressive" || a->strategy == "joint") && (a->final_loss == "huber" || a->final_loss == "squared") &&
         (a->loss == "huber" || a->loss == "soft-l1" || a->loss == "colmap") &&
         (a->object == "none" || a->object == "box" || a->object == "wall") &&
         (a->principal_point == "truth" || a->principal_point == "centre") &&
         (a->calibration_sharing == "auto" || a->calibration_sharing == "shared" || a->calibration_sharing == "per-date");
}

void writeList(const std::string& path, const std::vector<std::string>& names) {
  std::ofstream out(path);
  for (const auto& n : names) out << n << "\n";
}

// COLMAP with the protocol the issue names: each date's images extracted as one camera from the focal
// prior (OPENCV, self-calibrated), all pairs matched, date 1 by the mapper, then the mapper on every image
// with date 1's images held fixed. Returns false when a step failed (its log says why).
bool runColmap(const Args& a, const std::string& image_dir, const std::vector<std::string>& date1,
               const std::vector<std::string>& date2, double focal_prior, const Eigen::Vector2d& pp, const std::string& txt) {
  const std::string& w = a.work;
  const std::string db = w + "/colmap.db", log = " >> " + w + "/colmap.log 2>&1";
  fs::remove(db);
  fs::remove(w + "/colmap.log");
  for (const char* d : {"/colmap_date1", "/colmap_both"}) {
    fs::remove_all(w + d);
    fs::create_directories(w + d);
  }
  fs::remove_all(txt);
  fs::create_directories(txt);
  writeList(w + "/date1.txt", date1);
  writeList(w + "/date2.txt", date2);
  char params[160];
  std::snprintf(params, sizeof params, "%.3f,%.3f,%.3f,%.3f,0,0,0,0", focal_prior, focal_prior, pp.x(), pp.y());
  const std::string size = a.max_size > 0 ? std::to_string(a.max_size) : "3200";
  const std::string threads = " --SiftExtraction.num_threads " + std::to_string(a.threads);
  bool ok = true;
  for (const char* list : {"/date1.txt", "/date2.txt"})
    ok = ok && run("colmap feature_extractor --database_path " + db + " --image_path " + image_dir + " --image_list_path " +
                   w + list + " --ImageReader.single_camera 1 --ImageReader.camera_model OPENCV --ImageReader.camera_params " +
                   params + " --SiftExtraction.use_gpu 0 --SiftExtraction.max_image_size " + size + threads + log) == 0;
  ok = ok && run("colmap exhaustive_matcher --database_path " + db + " --SiftMatching.use_gpu 0 --SiftMatching.num_threads " +
                 std::to_string(a.threads) + log) == 0;
  ok = ok && run("colmap mapper --database_path " + db + " --image_path " + image_dir + " --image_list_path " + w +
                 "/date1.txt --output_path " + w + "/colmap_date1 --Mapper.num_threads " + std::to_string(a.threads) + log) == 0;
  ok = ok && fs::exists(w + "/colmap_date1/0/images.bin");
  ok = ok && run("colmap mapper --database_path " + db + " --image_path " + image_dir + " --input_path " + w +
                 "/colmap_date1/0 --output_path " + w + "/colmap_both --Mapper.fix_existing_images 1 --Mapper.num_threads " +
                 std::to_string(a.threads) + log) == 0;
  const std::string both = fs::exists(w + "/colmap_both/images.bin") ? w + "/colmap_both" : w + "/colmap_both/0";
  ok = ok && run("colmap model_converter --input_path " + both + " --output_path " + txt + " --output_type TXT" + log) == 0;
  return ok;
}

// One model's row: images per date, date-2 centre errors after the similarity on date 1's centres, focal errors.
struct Row {
  int registered1 = 0, registered2 = 0;
  double median_mm = -1.0, worst_mm = -1.0, worst_over_median = -1.0, focal1_pct = 0.0, focal2_pct = 0.0, seconds = 0.0,
         cpu_seconds = 0.0;
};

std::string rowText(const Row& r, std::size_t n1, std::size_t n2) {
  char b[260];
  std::snprintf(b, sizeof b, "%2d/%-2zu %2d/%-2zu %8.1f mm %8.1f mm %6.2f %+7.2f%% %+7.2f%% %7.0f s %7.0f cpu s", r.registered1,
                n1, r.registered2, n2, r.median_mm, r.worst_mm, r.worst_over_median, r.focal1_pct, r.focal2_pct, r.seconds,
                r.cpu_seconds);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  if (!parseArgs(argc, argv, &a)) {
    std::cerr << "usage: bench_registration_strecha STRECHA_SET [--work DIR] [--split even-odd|halves] [--max-image-size N] "
                 "[--focal-error F] [--prior-sigma M] [--seed N] [--threads N] [--colmap run|skip|reuse] "
                 "[--strategy progressive|joint] [--calibration test|refine-pp|test-pp|centre|free|no-radial|fixed] [--principal-point truth|centre] "
                 "[--calibration-sharing auto|shared|per-date] [--reuse-ours] [--object none|box|wall] [--object-coverage F] [--object-depth F] "
                 "[--loss-scale-px F] [--final-max-error-px F] [--loss huber|soft-l1|colmap] [--final-loss huber|squared] [--function-tolerance F] [--max-features N]\n";
    return 2;
  }
  const StrechaSet truth = volchange::strecha::readStrechaSet(a.set);
  const std::string& set_name = truth.name;
  if (a.work.empty())
    a.work = (fs::temp_directory_path() /
              ("volchange-bench-strecha-" + set_name + "-" + a.split + (a.object == "none" ? "" : "-" + a.object) +
               (a.principal_point == "truth" ? "" : "-pp-centre"))).string();
  fs::create_directories(a.work);
  std::printf("ground truth: %zu cameras, rotation read as %s, orthonormal to %.1e (re-orthonormalised)\n", truth.cameras.size(),
              truth.rotation_was_transposed ? "camera-to-world (transposed)" : "world-to-camera", truth.orthonormality_error);
  // The principal point both programs are given: K's (a calibrated camera) or the image centre (a focal
  // length alone, as from EXIF). COLMAP holds it (its default); ours tests a shift from it.
  const TrueCamera& first = truth.cameras.front();
  const Eigen::Vector2d principal_point = a.principal_point == "truth"
                                              ? Eigen::Vector2d(first.K(0, 2), first.K(1, 2))
                                              : Eigen::Vector2d(0.5 * (first.width - 1), 0.5 * (first.height - 1));
  const double true_focal = truth.focal();  // one focal length in both models
  const double focal_prior = true_focal * (1.0 + a.focal_error);
  const auto dates = volchange::strecha::splitDates(truth, volchange::strecha::parseSplit(a.split));
  const std::vector<std::string>& date1 = dates[0];
  const std::vector<std::string>& date2 = dates[1];
  const std::vector<std::string> all = truth.imageNames();
  // The new structure of date 2: painted into its images through the true cameras, both programs given the
  // same folder.
  std::string image_dir = a.set + "/images";
  std::optional<volchange::strecha::PlanarObject> object;
  if (a.object != "none") {
    object = a.object == "box" ? volchange::strecha::boxInFrontOfScene(truth, date2, a.object_coverage, a.object_depth)
                               : volchange::strecha::wallInFrontOfScene(truth, date2, a.object_coverage, a.object_depth);
    const auto rendered = volchange::strecha::renderObjectIntoImages(truth, *object, date2, a.work + "/images-" + a.object);
    image_dir = rendered.image_dir;
    const auto& front = object->faces.front();
    std::printf("%s %.2f x %.2f m (volume %.2f m3) painted into %zu of the %zu date-2 images, covering", a.object.c_str(),
                front.width, front.height, object->volume(), rendered.painted.size(), date2.size());
    for (const auto& [n, c] : rendered.coverage) std::printf(" %s %.0f%%", n.c_str(), 100.0 * c);
    std::printf("\n");
  }
  std::mt19937 rng(static_cast<unsigned>(a.seed));
  ProgressiveImplicitRegistration reg;
  ProgressiveImplicitRegistration::Options opt;
  if (a.max_size > 0) {
    opt.features.max_image_size = a.max_size;
    opt.full_size_pixels = 0.0;  // ours and COLMAP compared at the one working size
  }
  opt.num_threads = a.threads;
  if (a.loss_scale_px > 0.0) opt.reconstruction.bundle.loss_scale_px = a.loss_scale_px;
  if (a.final_max_error_px > 0.0) opt.reconstruction.final_max_error_px = a.final_max_error_px;
  if (a.function_tolerance >= 0.0) opt.reconstruction.bundle.function_tolerance = a.function_tolerance;
  if (a.max_features > 0) opt.features.max_features = a.max_features;
  opt.reconstruction.final_squared_loss = a.final_loss == "squared";
  if (a.loss == "soft-l1") opt.reconstruction.bundle.loss = BundleAdjustmentOptions::Loss::SoftL1;
  opt.reconstruction.colmap_losses = a.loss == "colmap";
  opt.calibration_sharing = a.calibration_sharing == "shared"     ? CalibrationSharing::Shared
                            : a.calibration_sharing == "per-date" ? CalibrationSharing::PerDate
                                                                  : CalibrationSharing::Auto;
  if (a.strategy == "joint") opt.strategy = RegistrationStrategy::JointAdjustment;
  if (a.calibration == "centre") {
    opt.reconstruction.bundle.refine_principal_point = opt.reconstruction.bundle.refine_tangential = false;
  } else if (a.calibration == "fixed") {
    auto& b = opt.reconstruction.bundle;
    b.refine_focal = b.refine_principal_point = b.refine_radial = b.refine_tangential = false;
  } else if (a.calibration == "refine-pp") {
    opt.reconstruction.bundle.refine_principal_point = true;
  } else if (a.calibration == "test-pp") {
    opt.reconstruction.bundle.refine_tangential = false;
  } else if (a.calibration == "free") {
    opt.reconstruction.bundle.refine_principal_point = true;
    opt.reconstruction.bundle.calibration_significance = 0.0;
  } else if (a.calibration == "no-radial") {
    opt.reconstruction.bundle.refine_radial = false;
  } else if (a.calibration != "test") {
    std::cerr << "the calibration rule must be test, refine-pp, test-pp, centre, free, no-radial or fixed\n";
    return 2;
  }
  reg.setOptions(opt);
  // Ours is kept as COLMAP text so that a change of the evaluation does not need the run again.
  const std::string ours_txt =
      a.work + "/volchange-" + a.strategy + "-" + a.calibration + (a.calibration_sharing == "auto" ? "" : "-" + a.calibration_sharing);
  const bool reuse_ours = a.reuse_ours && fs::exists(ours_txt + "/date2/images.txt");
  std::map<std::string, CameraPose> ours;
  std::map<std::string, double> ours_focal;  // per image, original pixels
  Row ours_row;
  std::string failure;
  auto keepModel = [](const ImageBlock& model, std::map<std::string, CameraPose>* poses, std::map<std::string, double>* focal) {
    for (const auto& im : model.images)
      if (im.registered) {
        (*poses)[im.name] = im.pose;
        (*focal)[im.name] = model.cameras[im.camera].intrinsics.atOriginalSize().focal();
      }
  };
  if (reuse_ours) {
    std::printf("volchange: the model of an earlier run, %s\n", ours_txt.c_str());
    for (const char* date : {"date1", "date2"})
      keepModel(readColmapText(ours_txt + "/" + date, image_dir, Eigen::Vector3d::Zero()), &ours, &ours_focal);
  } else {
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = cpuSeconds(RUSAGE_SELF);
    try {
      for (int d = 0; d < 2; ++d) {
        DateInput in = volchange::strecha::dateInput(truth, dates[d], d == 0 ? "date1" : "date2", a.prior_sigma, focal_prior,
                                                     &rng, image_dir);
        for (auto& im : in.images) im.principal_point_px = principal_point;
        std::cout << reg.addDate(in).FullReport() << "\n";
      }
    } catch (const std::exception& e) {
      failure = e.what();
      std::printf("volchange failed: %s\n", e.what());
    }
    ours_row.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ours_row.cpu_seconds = cpuSeconds(RUSAGE_SELF) - cpu_start;
    for (int d = 0; d < reg.dateCount(); ++d) {
      writeColmapText(ours_txt + "/" + reg.dateName(d), reg.date(d), Eigen::Vector3d::Zero());
      keepModel(reg.date(d), &ours, &ours_focal);
    }
  }

  std::map<std::string, CameraPose> colmap;
  std::map<std::string, double> colmap_focal;
  Row colmap_row;
  const std::string txt = a.work + "/colmap_txt";
  if (a.colmap == "reuse" && fs::exists(txt + "/images.txt")) {
    std::printf("COLMAP: the model of an earlier run, %s\n", txt.c_str());
    keepModel(readColmapText(txt, image_dir, Eigen::Vector3d::Zero()), &colmap, &colmap_focal);
  } else if (a.colmap != "skip" && std::system("command -v colmap > /dev/null 2>&1") == 0) {
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = cpuSeconds(RUSAGE_CHILDREN);
    const bool ok = runColmap(a, image_dir, date1, date2, focal_prior,
                                  // COLMAP's pixel centres are at +0.5
                                  principal_point + Eigen::Vector2d(0.5, 0.5), txt);
    colmap_row.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    colmap_row.cpu_seconds = cpuSeconds(RUSAGE_CHILDREN) - cpu_start;
    if (ok) keepModel(readColmapText(txt, image_dir, Eigen::Vector3d::Zero()), &colmap, &colmap_focal);
    else std::printf("COLMAP failed: see %s/colmap.log\n", a.work.c_str());
  } else if (a.colmap != "skip") {
    std::printf("colmap is not installed: its column is empty\n");
  }

  const double lever_m = truth.sceneDistance();
  std::printf("\n%s split %s, %zu images (date 1: %zu, date 2: %zu), working size %d px (0: default), focal prior %.1f px "
              "(truth %.1f, %+.1f%%); cameras %.2f m from the scene\n",
              a.set.c_str(), a.split.c_str(), all.size(), date1.size(), date2.size(), a.max_size, focal_prior, true_focal,
              100.0 * a.focal_error, lever_m);
  {
    // How weakly the date-1 centres fix the rotation about their own line: a millimetre of centre error
    // across it turns the fitted similarity by 1 mm / this spread.
    std::vector<Eigen::Vector3d> centres;
    for (const auto& n : date1) centres.push_back(truth.camera(n).centre());
    const auto eig = spreadOf(centres);
    const double across = std::sqrt(eig.eigenvalues()(0) + eig.eigenvalues()(1)), along = std::sqrt(eig.eigenvalues()(2));
    std::printf("date-1 centres: %.2f m along their line, %.3f m RMS across it: 1 mm across turns the fit by %.3f deg "
                "about the line\n", along, across, 0.001 / across * 180.0 / M_PI);
  }
  const std::string ours_label = "volchange " + a.strategy + " " + a.calibration;
  auto fillRow = [&](const std::map<std::string, CameraPose>& poses, const std::map<std::string, double>& focal,
                     const Errors& e, Row* r) {
    for (const auto& n : date1) r->registered1 += poses.count(n) ? 1 : 0;
    r->registered2 = e.registered;
    r->median_mm = 1000.0 * e.median_centre_m;
    double worst = 0.0;
    for (const auto& [n, pi] : e.per_image) worst = std::max(worst, pi.centre_m);
    r->worst_mm = 1000.0 * worst;
    r->worst_over_median = e.median_centre_m > 0.0 ? worst / e.median_centre_m : -1.0;
    auto focalError = [&](const std::vector<std::string>& names) {
      for (const auto& n : names)
        if (focal.count(n)) return 100.0 * (focal.at(n) / true_focal - 1.0);
      return 0.0;
    };
    r->focal1_pct = focalError(date1);
    r->focal2_pct = focalError(date2);
  };
  for (const Protocol protocol : {Protocol::Centres, Protocol::CentresAndOrientations}) {
    const Errors e_ours = evaluate(ours, truth, date1, date2, protocol, lever_m);
    const Errors e_colmap = evaluate(colmap, truth, date1, date2, protocol, lever_m);
    if (protocol == Protocol::Centres) {
      fillRow(ours, ours_focal, e_ours, &ours_row);
      fillRow(colmap, colmap_focal, e_colmap, &colmap_row);
    }
    std::printf("\ndate 1 on the truth by its %s\n", protocolName(protocol));
    std::printf("%-28s %9s %9s %9s %9s %11s %9s %9s %9s %9s %9s\n", "", "date-2", "median C", "median R", "common R",
                "about line", "rest R", "rel. R", "d1 C rms", "d1 across", "d1 R");
    auto row = [&](const std::string& label, const Errors& e) {
      std::printf("%-28s %7d/%zu %6.1f mm %5.3f deg %5.3f deg %+7.3f deg %5.3f deg %5.3f deg %6.2f mm %6.2f mm %5.3f deg\n",
                  label.c_str(), e.registered, date2.size(), 1000.0 * e.median_centre_m, e.median_rotation_deg,
                  e.common_rotation_deg, e.common_about_line_deg, e.median_residual_rotation_deg,
                  e.median_relative_rotation_deg, 1000.0 * e.date1_centre_rmse_m, 1000.0 * e.date1_centre_across_rmse_m,
                  e.date1_median_rotation_deg);
    };
    row(ours_label, e_ours);
    row("COLMAP 3.8 mapper", e_colmap);
    // One row per image, ours then COLMAP's; format writes a cell, false when the image is not in e.
    auto table = [&](const std::vector<std::string>& names, int width, auto format) {
      for (const auto& n : names) {
        auto cell = [&](const Errors& e) {
          char b[80];
          if (!format(e, n, b, sizeof b)) std::snprintf(b, sizeof b, "%*s", width, "not registered");
          return std::string(b);
        };
        std::printf("%-10s %s %s\n", n.c_str(), cell(e_ours).c_str(), cell(e_colmap).c_str());
      }
    };
    std::printf("per date-2 image: centre error mm / rotation error / relative rotation error / error less the common, deg\n"
                "%-10s %36s %36s\n", "image", "volchange", "COLMAP");
    table(date2, 36, [](const Errors& e, const std::string& n, char* b, std::size_t size) {
      const auto it = e.per_image.find(n);
      if (it == e.per_image.end()) return false;
      std::snprintf(b, size, "%7.1f mm %6.3f %6.3f %6.3f deg", 1000.0 * it->second.centre_m, it->second.rotation_deg,
                    it->second.relative_rotation_deg, it->second.residual_rotation_deg);
      return true;
    });
    std::printf("per date-1 image: centre residual across the line, towards the scene / normal to it, mm; orientation error "
                "about the line, deg (common: %+.3f / %+.3f)\n%-10s %30s %30s\n", e_ours.date1_common_about_line_deg,
                e_colmap.date1_common_about_line_deg, "image", "volchange", "COLMAP");
    table(date1, 30, [](const Errors& e, const std::string& n, char* b, std::size_t size) {
      const auto it = e.date1_per_image.find(n);
      if (it == e.date1_per_image.end()) return false;
      std::snprintf(b, size, "%+6.2f %+6.2f mm %+7.3f deg", 1000.0 * it->second.across_in_m, 1000.0 * it->second.across_out_m,
                    it->second.about_line_deg);
      return true;
    });
  }
  if (!colmap.empty() && !ours.empty())
    std::printf("\nvolchange's date 2 on COLMAP's date 1 (carried through the date-1 orientations and centres, then COLMAP's "
                "centres-only fit): date-2 median %.1f mm (volchange %.1f, COLMAP %.1f)\n",
                1000.0 * medianThroughOtherDate1(ours, colmap, truth, date1, date2), ours_row.median_mm, colmap_row.median_mm);
  for (const auto& [label, poses] : {std::make_pair("volchange", &ours), std::make_pair("COLMAP", &colmap)}) {
    const ProtocolResolution r = protocolResolution(*poses, truth, date1, date2);
    if (r.sigma_m >= 0.0)
      std::printf("resolution of the centres-only fit, %s: date-1 centres scatter %.2f mm per coordinate about the truth "
                  "-> date-2 cameras moved %.1f mm (median, 1 sigma)\n",
                  label, 1000.0 * r.sigma_m, 1000.0 * r.date2_sigma_m);
  }
  std::printf("\nset / split | date 1, date 2 registered, date-2 median and worst centre error, worst / median, focal error date 1, "
              "date 2, wall seconds, CPU seconds (user + system): volchange | COLMAP\n");
  if (!reuse_ours && colmap_row.cpu_seconds > 0.0)
    std::printf("CPU volchange / COLMAP (feature extraction + exhaustive matching + mapper twice): %.0f / %.0f s = %.2f\n",
                ours_row.cpu_seconds, colmap_row.cpu_seconds, ours_row.cpu_seconds / colmap_row.cpu_seconds);
  std::printf("TABLE %-15s %-8s | %s | %s%s\n", set_name.c_str(), a.split.c_str(), rowText(ours_row, date1.size(), date2.size()).c_str(),
              a.colmap == "skip" ? "not run" : rowText(colmap_row, date1.size(), date2.size()).c_str(),
              failure.empty() ? "" : (" | volchange: " + failure).c_str());
  return 0;
}
