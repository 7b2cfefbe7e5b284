// Strecha fountain-P11 / Herz-Jesus-P8 split into two "dates" (even, odd images), priors = true centres +
// 0.3 m noise. Date 1 is aligned to the truth by a similarity; the date-2 camera centres' median error and
// the rotation error are reported, beside Debian's COLMAP mapper on all images aligned the same way.
//
//   bench_registration_strecha SHARED/data/strecha/fountain-P11 [WORKDIR] [MAX_IMAGE_SIZE] [skip-colmap|colmap|reuse-colmap]
//                              [progressive|joint] [test|test-pp|centre|free]
//
// The joint strategy (both dates in one adjustment, as COLMAP's mapper has them) tells how much of a
// difference to COLMAP comes from holding date 1 fixed at its own error. The last argument is how the
// principal point and p1 p2 are treated: tested for significance (the default rule), held at the centre,
// or always refined.

#include <volchange/registration/colmap_text.h>
#include <volchange/registration/progressive_implicit_registration.h>
#include <volchange/registration/similarity_datum.h>

#include <Eigen/Dense>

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
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (const auto& [n, t] : truth) {
      const Eigen::Matrix3d R = transpose ? raw[n].transpose() : raw[n];
      const Eigen::Vector3d z = R.row(2).transpose();
      const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - z * z.transpose();
      A += P;
      b += P * t.C;
    }
    const Eigen::Vector3d X = A.ldlt().solve(b);
    int front = 0;
    for (const auto& [n, t] : truth) front += ((transpose ? raw[n].transpose() : raw[n]).row(2).dot(X - t.C) > 0) ? 1 : 0;
    return front;
  };
  const bool transpose = frontCount(true) >= frontCount(false);
  for (auto& [n, t] : truth) t.R_w2c = transpose ? raw[n].transpose() : raw[n];
  std::printf("ground truth: %zu cameras, rotation read as %s\n", truth.size(),
              transpose ? "camera-to-world (transposed)" : "world-to-camera");
  return truth;
}

Eigen::Matrix3d truthK(const std::string& set) {
  std::ifstream in(set + "/images/K.txt");
  Eigen::Matrix3d K;
  for (int i = 0; i < 9; ++i) in >> K(i / 3, i % 3);
  return K;
}

struct Errors {
  double median_centre_m = -1.0;
  double median_rotation_deg = -1.0;
  /// The rotation of each image relative to its nearest date-1 image against the true one: free of the
  /// similarity's rotation, which 4-6 centres nearly on a line leave weakly determined about that line.
  double median_relative_rotation_deg = -1.0;
  int registered = 0;
  struct PerImage {
    double centre_m, rotation_deg, relative_rotation_deg;
  };
  /// Per evaluated image: a median over 4-5 cameras moves with any one of them.
  std::map<std::string, PerImage> per_image;
};

double median(std::vector<double> v) {
  if (v.empty()) return -1.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Aligns the images named in `reference` to the truth, then measures the images named in `evaluated`.
Errors evaluate(const std::map<std::string, CameraPose>& poses, const std::map<std::string, Truth>& truth,
                const std::vector<std::string>& reference, const std::vector<std::string>& evaluated) {
  std::vector<Eigen::Vector3d> from, to;
  for (const auto& n : reference)
    if (poses.count(n)) {
      from.push_back(poses.at(n).centre());
      to.push_back(truth.at(n).C);
    }
  Errors e;
  if (from.size() < 3) return e;
  const Similarity s = estimateSimilarity(from, to);
  std::vector<double> c, r, rr;
  for (const auto& n : evaluated) {
    if (!poses.count(n)) continue;
    c.push_back((s.apply(poses.at(n).centre()) - truth.at(n).C).norm());
    r.push_back(rotationAngleDegrees(poses.at(n).rotation() * s.rotation.transpose(), truth.at(n).R_w2c));
    std::string nearest;
    for (const auto& m : reference)
      if (poses.count(m) && (nearest.empty() || (truth.at(m).C - truth.at(n).C).norm() < (truth.at(nearest).C - truth.at(n).C).norm()))
        nearest = m;
    rr.push_back(rotationAngleDegrees(poses.at(n).rotation() * poses.at(nearest).rotation().transpose(),
                                      truth.at(n).R_w2c * truth.at(nearest).R_w2c.transpose()));
    e.per_image[n] = {c.back(), r.back(), rr.back()};
  }
  e.median_centre_m = median(c);
  e.median_rotation_deg = median(r);
  e.median_relative_rotation_deg = median(rr);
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
                 "[progressive|joint] [test|test-pp|centre|free]\n";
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
  opt.num_threads = 2;
  const std::string strategy = argc > 5 ? argv[5] : "progressive";
  if (strategy == "joint") opt.strategy = RegistrationStrategy::JointAdjustment;
  else if (strategy != "progressive") {
    std::cerr << "strategy must be progressive or joint\n";
    return 2;
  }
  const std::string decentering = argc > 6 ? argv[6] : "test";
  if (decentering == "centre") {
    opt.reconstruction.bundle.refine_principal_point = opt.reconstruction.bundle.refine_tangential = false;
  } else if (decentering == "test-pp") {
    opt.reconstruction.bundle.refine_tangential = false;
  } else if (decentering == "free") {
    opt.reconstruction.bundle.decentering_significance = 0.0;
  } else if (decentering != "test") {
    std::cerr << "the decentering rule must be test, test-pp, centre or free\n";
    return 2;
  }
  reg.setOptions(opt);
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
  const double ours_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("true K (original pixels): f %.1f %.1f, principal point %.1f %.1f\n", truthK(set)(0, 0), truthK(set)(1, 1),
              truthK(set)(0, 2), truthK(set)(1, 2));
  for (int d = 0; d < 2; ++d)
    for (const auto& cam : reg.date(d).cameras) {
      const CameraIntrinsics c = cam.intrinsics.atOriginalSize();
      std::printf("date %d camera (original pixels): f %.1f, principal point %.1f %.1f, k1 %.4f k2 %.4f p1 %.5f p2 %.5f\n",
                  d + 1, c.params[CameraIntrinsics::kFocal], c.params[CameraIntrinsics::kCx], c.params[CameraIntrinsics::kCy],
                  c.params[CameraIntrinsics::kK1], c.params[CameraIntrinsics::kK2], c.params[CameraIntrinsics::kP1],
                  c.params[CameraIntrinsics::kP2]);
    }
  std::map<std::string, CameraPose> ours;
  for (int d = 0; d < 2; ++d)
    for (const auto& im : reg.date(d).images)
      if (im.registered) ours[im.name] = im.pose;
  const Errors e_ours = evaluate(ours, truth, even, odd);

  Errors e_colmap;
  double colmap_seconds = 0.0;
  const std::string colmap_mode = argc > 4 ? argv[4] : "colmap";
  const std::string txt = work + "/colmap_txt";
  const bool reuse = colmap_mode == "reuse-colmap" && fs::exists(txt + "/images.txt");
  auto evaluateColmap = [&] {
    std::map<std::string, CameraPose> colmap;
    for (const auto& im : readColmapText(txt, set + "/images", Eigen::Vector3d::Zero()).images) colmap[im.name] = im.pose;
    return evaluate(colmap, truth, even, odd);
  };
  if (reuse) {
    std::printf("COLMAP: the model of an earlier run, %s\n", txt.c_str());
    e_colmap = evaluateColmap();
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
    if (ok) {
      e_colmap = evaluateColmap();
    } else {
      std::printf("COLMAP failed: see %s/colmap.log\n", work.c_str());
    }
  } else {
    std::printf("colmap is not installed: its column is empty\n");
  }
  std::printf("\n%s, %zu images (date 1: %zu even, date 2: %zu odd), working size %d px\n", set.c_str(), all.size(),
              even.size(), odd.size(), max_size);
  std::printf("%-28s %12s %14s %10s %14s %8s\n", "", "date-2 reg.", "median C err", "median R", "median rel. R",
              "seconds");
  auto row = [&](const std::string& label, const Errors& e, double seconds) {
    std::printf("%-28s %8d/%-3zu %12.4f m %8.4f deg %10.4f deg %8.1f\n", label.c_str(), e.registered, odd.size(),
                e.median_centre_m, e.median_rotation_deg, e.median_relative_rotation_deg, seconds);
  };
  row("volchange " + strategy + " " + decentering, e_ours, ours_seconds);
  row("COLMAP 3.8 mapper (all)", e_colmap, colmap_seconds);
  std::printf("\nper date-2 image: centre error mm / rotation error deg / relative rotation error deg\n%-14s %32s %32s\n",
              "image", "volchange", "COLMAP");
  for (const auto& n : odd) {
    auto cell = [&](const Errors& e) {
      char b[64];
      const auto it = e.per_image.find(n);
      if (it == e.per_image.end()) std::snprintf(b, sizeof b, "%32s", "not registered");
      else
        std::snprintf(b, sizeof b, "%9.1f mm %7.3f deg %7.3f deg", 1000.0 * it->second.centre_m, it->second.rotation_deg,
                      it->second.relative_rotation_deg);
      return std::string(b);
    };
    std::printf("%-14s %s %s\n", n.c_str(), cell(e_ours).c_str(), cell(e_colmap).c_str());
  }
  return 0;
}
