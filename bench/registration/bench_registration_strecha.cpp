// Strecha fountain-P11 / Herz-Jesus-P8 split into two "dates" (even, odd images), priors = true centres +
// 0.3 m noise. Date 1 is aligned to the truth by a similarity; the date-2 camera centres' median error and
// the rotation error are reported, beside Debian's COLMAP mapper on all images aligned the same way.
//
//   bench_registration_strecha SHARED/data/strecha/fountain-P11 [WORKDIR] [MAX_IMAGE_SIZE] [skip-colmap|colmap|reuse-colmap]
//                              [progressive|joint] [test|test-pp|centre|free|no-radial] [run|reuse-ours]
//
// The joint strategy (both dates in one adjustment, as COLMAP's mapper has them) tells how much of a
// difference to COLMAP comes from holding date 1 fixed at its own error. The sixth argument is how k1 k2,
// the principal point and p1 p2 are treated: each group tested for significance (test, the default rule),
// p1 p2 held (test-pp), principal point and p1 p2 held at the centre and zero (centre), all refined (free),
// or k1 k2 held at zero and the rest tested (no-radial; the Strecha images are published undistorted).
// The seventh, reuse-ours, evaluates the model an earlier run wrote to WORKDIR.
//
// Two protocols put date 1 on the truth, both applied alike to ours and to COLMAP's:
//  - centres: the similarity from the date-1 camera centres alone (the issue's protocol). Herz-Jesus has
//    4 date-1 centres within a few decimetres of a line: the rotation about that line rests on those
//    decimetres, and every date-2 camera inherits its error.
//  - centres+orientations: the same similarity with the date-1 orientations in the fit as well, each
//    orientation residual weighed as the displacement it causes at the scene (the mean distance from the
//    cameras to where their optical axes meet).
// Each date-2 rotation error is split into the rotation all of them share (their chordal mean, with its
// component about the date-1 line of centres) and the rest; the date-1 cameras' own error is given too.

#include <volchange/registration/colmap_text.h>
#include <volchange/registration/progressive_implicit_registration.h>
#include <volchange/registration/similarity_datum.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <random>

namespace fs = std::filesystem;
using namespace volchange::registration;

namespace {

struct Truth {
  Eigen::Matrix3d R_w2c;
  Eigen::Vector3d C;
  double focal;
};

Eigen::Matrix3d nearestRotation(const Eigen::Matrix3d& m) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

// The point nearest to every camera's optical axis (least squares).
Eigen::Vector3d axesMeetingPoint(const std::vector<Eigen::Matrix3d>& R_w2c, const std::vector<Eigen::Vector3d>& C) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < C.size(); ++i) {
    const Eigen::Vector3d z = R_w2c[i].row(2).transpose();
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - z * z.transpose();
    A += P;
    b += P * C[i];
  }
  return A.ldlt().solve(b);
}

// The file holds K, distortion, a rotation and the centre. Which way the rotation goes is settled from
// the data: the cameras all look at the scene, so the optical axes must meet in front of every camera.
std::map<std::string, Truth> readTruth(const std::string& set) {
  std::map<std::string, Eigen::Matrix3d> raw;
  std::map<std::string, Truth> truth;
  for (const auto& e : fs::directory_iterator(set + "/gt_dense_cameras")) {
    std::ifstream in(e.path());
    Eigen::Matrix3d K, R;
    Eigen::Vector3d d, C;
    for (int i = 0; i < 9; ++i) in >> K(i / 3, i % 3);
    for (int i = 0; i < 3; ++i) in >> d(i);
    for (int i = 0; i < 9; ++i) in >> R(i / 3, i % 3);
    for (int i = 0; i < 3; ++i) in >> C(i);
    const std::string name = e.path().filename().string().substr(0, e.path().filename().string().size() - 7);
    raw[name] = R;
    truth[name] = {R, C, K(0, 0)};
  }
  auto frontCount = [&](bool transpose) {
    std::vector<Eigen::Matrix3d> R;
    std::vector<Eigen::Vector3d> C;
    for (const auto& [n, t] : truth) {
      R.push_back(transpose ? raw[n].transpose() : raw[n]);
      C.push_back(t.C);
    }
    const Eigen::Vector3d X = axesMeetingPoint(R, C);
    int front = 0;
    for (const auto& [n, t] : truth) front += ((transpose ? raw[n].transpose() : raw[n]).row(2).dot(X - t.C) > 0) ? 1 : 0;
    return front;
  };
  const bool transpose = frontCount(true) >= frontCount(false);
  // Six digits leave the rotations orthonormal to ~1e-6 only, as much as the cosine of a 0.05 degree
  // error differs from 1: the nearest rotation is the truth.
  double worst = 0.0;
  for (auto& [n, t] : truth) {
    worst = std::max(worst, (raw[n] * raw[n].transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff());
    t.R_w2c = nearestRotation(transpose ? raw[n].transpose() : raw[n]);
  }
  std::printf("ground truth: %zu cameras, rotation read as %s, orthonormal to %.1e (re-orthonormalised)\n",
              truth.size(), transpose ? "camera-to-world (transposed)" : "world-to-camera", worst);
  return truth;
}

Eigen::Matrix3d truthK(const std::string& set) {
  std::ifstream in(set + "/images/K.txt");
  Eigen::Matrix3d K;
  for (int i = 0; i < 9; ++i) in >> K(i / 3, i % 3);
  return K;
}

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
Errors evaluate(const std::map<std::string, CameraPose>& poses, const std::map<std::string, Truth>& truth,
                const std::vector<std::string>& reference, const std::vector<std::string>& evaluated, Protocol protocol,
                double lever_m) {
  std::vector<Eigen::Vector3d> from, to;
  std::vector<Eigen::Matrix3d> R_from, R_to;
  for (const auto& n : reference)
    if (poses.count(n)) {
      from.push_back(poses.at(n).centre());
      to.push_back(truth.at(n).C);
      R_from.push_back(poses.at(n).rotation());
      R_to.push_back(truth.at(n).R_w2c);
    }
  Errors e;
  if (from.size() < 3) return e;
  const Similarity s = protocol == Protocol::Centres ? estimateSimilarity(from, to)
                                                     : fitWithOrientations(from, to, R_from, R_to, lever_m);
  // The world-frame error of a camera: identity when right, the same rotation for all when the datum is off.
  auto worldError = [&](const std::string& n) {
    return Eigen::Matrix3d(truth.at(n).R_w2c.transpose() * poses.at(n).rotation() * s.rotation.transpose());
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

  const Eigen::Matrix3d common = commonOf(evaluated);
  e.common_rotation_deg = rotationAngleDegrees(common, Eigen::Matrix3d::Identity());
  e.common_about_line_deg = rotationVector(common).dot(line) * 180.0 / M_PI;
  std::vector<double> c, r, rr, rest;
  for (const auto& n : evaluated) {
    if (!poses.count(n)) continue;
    c.push_back((s.apply(poses.at(n).centre()) - truth.at(n).C).norm());
    r.push_back(rotationAngleDegrees(worldError(n), Eigen::Matrix3d::Identity()));
    rest.push_back(rotationAngleDegrees(worldError(n), common));
    std::string nearest;
    for (const auto& m : reference)
      if (poses.count(m) && (nearest.empty() || (truth.at(m).C - truth.at(n).C).norm() < (truth.at(nearest).C - truth.at(n).C).norm()))
        nearest = m;
    rr.push_back(rotationAngleDegrees(poses.at(n).rotation() * poses.at(nearest).rotation().transpose(),
                                      truth.at(n).R_w2c * truth.at(nearest).R_w2c.transpose()));
    e.per_image[n] = {c.back(), r.back(), rr.back(), rest.back()};
  }
  e.median_centre_m = median(c);
  e.median_rotation_deg = median(r);
  e.median_relative_rotation_deg = median(rr);
  e.median_residual_rotation_deg = median(rest);
  e.registered = static_cast<int>(c.size());
  return e;
}

int run(const std::string& command) {
  std::printf("$ %s\n", command.c_str());
  std::fflush(stdout);
  return std::system(command.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: bench_registration_strecha STRECHA_SET [WORKDIR] [MAX_IMAGE_SIZE] [skip-colmap|colmap|reuse-colmap] "
                 "[progressive|joint] [test|test-pp|centre|free|no-radial] [run|reuse-ours]\n";
    return 2;
  }
  const std::string set = argv[1];
  const std::string work = argc > 2 ? argv[2] : (fs::temp_directory_path() / "volchange-bench-strecha").string();
  const int max_size = argc > 3 ? std::atoi(argv[3]) : 2000;
  fs::create_directories(work);
  const auto truth = readTruth(set);
  std::vector<std::string> even, odd, all;
  for (const auto& [n, t] : truth) {
    (all.size() % 2 == 0 ? even : odd).push_back(n);
    all.push_back(n);
  }
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.3);
  ProgressiveImplicitRegistration reg;
  ProgressiveImplicitRegistration::Options opt;
  opt.features.max_image_size = max_size;
  opt.full_size_pixels = 0.0;  // ours and COLMAP compared at the one working size
  opt.num_threads = 2;
  const std::string strategy = argc > 5 ? argv[5] : "progressive";
  if (strategy == "joint") opt.strategy = RegistrationStrategy::JointAdjustment;
  else if (strategy != "progressive") {
    std::cerr << "strategy must be progressive or joint\n";
    return 2;
  }
  const std::string calibration = argc > 6 ? argv[6] : "test";
  if (calibration == "centre") {
    opt.reconstruction.bundle.refine_principal_point = opt.reconstruction.bundle.refine_tangential = false;
  } else if (calibration == "test-pp") {
    opt.reconstruction.bundle.refine_tangential = false;
  } else if (calibration == "free") {
    opt.reconstruction.bundle.calibration_significance = 0.0;
  } else if (calibration == "no-radial") {
    opt.reconstruction.bundle.refine_radial = false;
  } else if (calibration != "test") {
    std::cerr << "the calibration rule must be test, test-pp, centre, free or no-radial\n";
    return 2;
  }
  reg.setOptions(opt);
  // Ours is kept as COLMAP text so that a change of the evaluation does not need the 3-4 minutes again.
  const std::string ours_txt = work + "/volchange-" + strategy + "-" + calibration;
  const bool reuse_ours = argc > 7 && std::string(argv[7]) == "reuse-ours" && fs::exists(ours_txt + "/odd/images.txt");
  std::map<std::string, CameraPose> ours;
  double ours_seconds = 0.0;
  if (reuse_ours) {
    std::printf("volchange: the model of an earlier run, %s\n", ours_txt.c_str());
    for (const char* date : {"even", "odd"})
      for (const auto& im : readColmapText(ours_txt + "/" + date, set + "/images", Eigen::Vector3d::Zero()).images)
        ours[im.name] = im.pose;
  } else {
    const auto start = std::chrono::steady_clock::now();
    for (const auto* names : {&even, &odd}) {
      DateInput d;
      d.name = names == &even ? "even" : "odd";
      for (const auto& n : *names) {
        ImageInput in;
        in.path = set + "/images/" + n;
        in.name = n;
        in.prior.centre = truth.at(n).C + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
        in.prior.sigma_m = 0.3;
        in.prior.valid = true;
        in.focal_px = truth.at(n).focal;
        d.images.push_back(in);
      }
      std::cout << reg.addDate(d).FullReport() << "\n";
    }
    ours_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("true K (original pixels): f %.1f %.1f, principal point %.1f %.1f\n", truthK(set)(0, 0),
                truthK(set)(1, 1), truthK(set)(0, 2), truthK(set)(1, 2));
    for (int d = 0; d < 2; ++d) {
      for (const auto& cam : reg.date(d).cameras) {
        const CameraIntrinsics c = cam.intrinsics.atOriginalSize();
        std::printf("date %d camera (original pixels): f %.1f, principal point %.1f %.1f, k1 %.4f k2 %.4f p1 %.5f p2 %.5f\n",
                    d + 1, c.params[CameraIntrinsics::kFocal], c.params[CameraIntrinsics::kCx],
                    c.params[CameraIntrinsics::kCy], c.params[CameraIntrinsics::kK1], c.params[CameraIntrinsics::kK2],
                    c.params[CameraIntrinsics::kP1], c.params[CameraIntrinsics::kP2]);
      }
      writeColmapText(ours_txt + "/" + reg.dateName(d), reg.date(d), Eigen::Vector3d::Zero());
      for (const auto& im : reg.date(d).images)
        if (im.registered) ours[im.name] = im.pose;
    }
  }

  std::map<std::string, CameraPose> colmap;
  double colmap_seconds = 0.0;
  const std::string colmap_mode = argc > 4 ? argv[4] : "colmap";
  const std::string txt = work + "/colmap_txt";
  const bool reuse = colmap_mode == "reuse-colmap" && fs::exists(txt + "/images.txt");
  auto readColmap = [&] {
    for (const auto& im : readColmapText(txt, set + "/images", Eigen::Vector3d::Zero()).images) colmap[im.name] = im.pose;
  };
  if (reuse) {
    std::printf("COLMAP: the model of an earlier run, %s\n", txt.c_str());
    readColmap();
  } else if (colmap_mode != "skip-colmap" && std::system("command -v colmap > /dev/null 2>&1") == 0) {
    const std::string db = work + "/colmap.db", sparse = work + "/colmap_sparse";
    fs::remove(db);
    fs::remove_all(sparse);
    fs::create_directories(sparse);
    fs::create_directories(txt);
    const auto cstart = std::chrono::steady_clock::now();
    const std::string size = std::to_string(max_size);
    bool ok = run("colmap feature_extractor --database_path " + db + " --image_path " + set +
                  "/images --ImageReader.single_camera 1 --ImageReader.camera_model OPENCV --SiftExtraction.use_gpu 0 "
                  "--SiftExtraction.max_image_size " + size + " > " + work + "/colmap.log 2>&1") == 0;
    ok = ok && run("colmap exhaustive_matcher --database_path " + db + " --SiftMatching.use_gpu 0 >> " + work +
                   "/colmap.log 2>&1") == 0;
    ok = ok && run("colmap mapper --database_path " + db + " --image_path " + set + "/images --output_path " + sparse +
                   " >> " + work + "/colmap.log 2>&1") == 0;
    ok = ok && run("colmap model_converter --input_path " + sparse + "/0 --output_path " + txt +
                   " --output_type TXT >> " + work + "/colmap.log 2>&1") == 0;
    colmap_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - cstart).count();
    if (ok) readColmap();
    else std::printf("COLMAP failed: see %s/colmap.log\n", work.c_str());
  } else {
    std::printf("colmap is not installed: its column is empty\n");
  }

  double lever_m = 0.0;
  {
    std::vector<Eigen::Matrix3d> R;
    std::vector<Eigen::Vector3d> C;
    for (const auto& [n, t] : truth) {
      R.push_back(t.R_w2c);
      C.push_back(t.C);
    }
    const Eigen::Vector3d X = axesMeetingPoint(R, C);
    for (const auto& c : C) lever_m += (X - c).norm() / static_cast<double>(C.size());
  }
  std::printf("\n%s, %zu images (date 1: %zu even, date 2: %zu odd), working size %d px; cameras %.2f m from the "
              "scene\n", set.c_str(), all.size(), even.size(), odd.size(), max_size, lever_m);
  {
    // How weakly the date-1 centres fix the rotation about their own line: a millimetre of centre error
    // across it turns the fitted similarity by 1 mm / this spread.
    std::vector<Eigen::Vector3d> centres;
    for (const auto& n : even) centres.push_back(truth.at(n).C);
    const auto eig = spreadOf(centres);
    const double across = std::sqrt(eig.eigenvalues()(0) + eig.eigenvalues()(1)), along = std::sqrt(eig.eigenvalues()(2));
    std::printf("date-1 centres: %.2f m along their line, %.3f m RMS across it: 1 mm across turns the fit by %.3f deg "
                "about the line\n", along, across, 0.001 / across * 180.0 / M_PI);
  }
  const std::string ours_label = "volchange " + strategy + " " + calibration;
  for (const Protocol protocol : {Protocol::Centres, Protocol::CentresAndOrientations}) {
    const Errors e_ours = evaluate(ours, truth, even, odd, protocol, lever_m);
    const Errors e_colmap = evaluate(colmap, truth, even, odd, protocol, lever_m);
    std::printf("\ndate 1 on the truth by its %s\n", protocolName(protocol));
    std::printf("%-28s %9s %9s %9s %9s %11s %9s %9s %9s %9s %9s %7s\n", "", "date-2", "median C", "median R", "common R",
                "about line", "rest R", "rel. R", "d1 C rms", "d1 across", "d1 R", "seconds");
    auto row = [&](const std::string& label, const Errors& e, double seconds) {
      std::printf("%-28s %7d/%zu %6.1f mm %5.3f deg %5.3f deg %+7.3f deg %5.3f deg %5.3f deg %6.1f mm %6.1f mm %5.3f deg %7.1f\n",
                  label.c_str(), e.registered, odd.size(), 1000.0 * e.median_centre_m, e.median_rotation_deg,
                  e.common_rotation_deg, e.common_about_line_deg, e.median_residual_rotation_deg,
                  e.median_relative_rotation_deg, 1000.0 * e.date1_centre_rmse_m, 1000.0 * e.date1_centre_across_rmse_m,
                  e.date1_median_rotation_deg, seconds);
    };
    row(ours_label, e_ours, ours_seconds);
    row("COLMAP 3.8 mapper (all)", e_colmap, colmap_seconds);
    std::printf("per date-2 image: centre error mm / rotation error / relative rotation error / error less the common, deg\n"
                "%-10s %36s %36s\n", "image", "volchange", "COLMAP");
    for (const auto& n : odd) {
      auto cell = [&](const Errors& e) {
        char b[80];
        const auto it = e.per_image.find(n);
        if (it == e.per_image.end()) std::snprintf(b, sizeof b, "%36s", "not registered");
        else
          std::snprintf(b, sizeof b, "%7.1f mm %6.3f %6.3f %6.3f deg", 1000.0 * it->second.centre_m,
                        it->second.rotation_deg, it->second.relative_rotation_deg, it->second.residual_rotation_deg);
        return std::string(b);
      };
      std::printf("%-10s %s %s\n", n.c_str(), cell(e_ours).c_str(), cell(e_colmap).c_str());
    }
  }
  return 0;
}
