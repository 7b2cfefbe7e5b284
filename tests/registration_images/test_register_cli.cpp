// volchange register as a user runs it: a manifest of two synthetic dates with priors CSVs, the COLMAP
// text model, poses.csv, sparse.ply and registration.json it writes, COLMAP's own reader on the model
// (when colmap is installed), a COLMAP model as the fixed reference, and the errors a user can meet.

#include "synthetic_survey.h"

#include <volchange/common/cloud_io.h>
#include <volchange/registration/colmap_text.h>
#include <volchange/registration/image_priors.h>
#include <volchange/registration/similarity_datum.h>

#include <test_support.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace volchange::registration {
namespace {

namespace fs = std::filesystem;
using test::runVolchange;
using test::syntheticSurvey;

std::string writeManifest(const std::string& path, const std::vector<const test::SyntheticDate*>& dates, bool priors = true) {
  std::ofstream m(path);
  m << "date,images,priors\n";
  for (const auto* d : dates) m << d->name << "," << d->folder << "," << (priors ? d->priors_csv : "") << "\n";
  return path;
}

std::vector<std::string> fastOptions() {
  return {"--threads", "2", "--max-features", "1200", "--neighbours", "6", "--focal-px", "582", "-q"};
}

std::vector<std::string> args(std::vector<std::string> a, const std::vector<std::string>& more) {
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

TEST(RegisterCli, WritesColmapModelPosesTiePointsAndReport) {
  const auto& survey = syntheticSurvey();
  test::TempDir dir;
  const std::string manifest = writeManifest(dir.file("manifest.csv"), {&survey.dates[0], &survey.dates[1]});
  const std::string out = dir.file("out");
  const auto r = runVolchange(args({"register", manifest, "-o", out}, fastOptions()));
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  std::printf("%s(%.1f s)\n", r.out.c_str(), r.seconds);

  const auto report = nlohmann::json::parse(test::readText(out + "/registration.json"));
  ASSERT_EQ(report["dates"].size(), 2u);
  for (const auto& d : report["dates"]) {
    EXPECT_EQ(d["images_registered"].get<int>(), d["images_given"].get<int>()) << d["date"];
    EXPECT_LT(d["reprojection_rmse_px"].get<double>(), 0.5);
    EXPECT_GT(d["tie_points"].get<int>(), 500);
  }
  EXPECT_GT(report["dates"][1]["cross_date_tie_points"].get<int>(), 100);
  // Date 1 is put on its 2 m GPS: 12 stations over 27 x 18 m fix its tilt to a few degrees only, as the
  // true stations predict; date 2 rests on date 1, not on a datum of its own.
  std::vector<Eigen::Vector3d> stations;
  for (const auto& c : survey.dates[0].truth) stations.push_back(c.pose.centre());
  EXPECT_NEAR(report["dates"][0]["datum_rotation_sigma_deg"].get<double>(), weakestRotationSigmaDegrees(stations, 2.0),
              0.2 * weakestRotationSigmaDegrees(stations, 2.0));
  EXPECT_EQ(report["dates"][1]["datum_rotation_sigma_deg"].get<double>(), 0.0);

  // The COLMAP model read back gives the camera centres poses.csv states, in global coordinates.
  const ImageBlock model = readColmapText(out + "/d2/sparse", survey.dates[1].folder, Eigen::Vector3d::Zero());
  ASSERT_EQ(model.images.size(), survey.dates[1].truth.size());
  std::ifstream poses(out + "/d2/poses.csv");
  std::string line;
  std::getline(poses, line);
  EXPECT_EQ(line, "image,x,y,z,qw,qx,qy,qz,omega,phi,kappa,registered,note");
  int rows = 0;
  while (std::getline(poses, line)) {
    std::stringstream s(line);
    std::string name, cell;
    std::getline(s, name, ',');
    Eigen::Vector3d c;
    for (int k = 0; k < 3; ++k) {
      std::getline(s, cell, ',');
      c[k] = std::stod(cell);
    }
    for (const auto& im : model.images) {
      if (im.name == name) {
        EXPECT_LT((im.pose.centre() - c).norm(), 1e-6) << name;
      }
    }
    ++rows;
  }
  EXPECT_EQ(rows, static_cast<int>(model.images.size()));
  // The priors' frame: the centres are within a few GPS sigmas of the noisy priors.
  const auto priors = readPriorsCsv(survey.dates[1].priors_csv, 1.0);
  for (const auto& im : model.images) EXPECT_LT((im.pose.centre() - priors.at(im.name).centre).norm(), 8.0) << im.name;

  const PointCloud tie = readCloud(out + "/d2/sparse.ply");
  EXPECT_EQ(static_cast<int>(tie.size()), report["dates"][1]["tie_points"].get<int>());
  ASSERT_NE(tie.field("observations"), nullptr);

  if (test::runProgram("sh", {"-c", "command -v colmap"}).exit_code != 0) {
    std::printf("colmap is not installed: model_analyzer check skipped\n");
  } else {
    const auto a = test::runProgram("colmap", {"model_analyzer", "--path", out + "/d2/sparse"});
    EXPECT_EQ(a.exit_code, 0) << a.err;
    const std::string text = a.out + a.err;
    EXPECT_NE(text.find("Registered images: " + std::to_string(model.images.size())), std::string::npos) << text;
    EXPECT_NE(text.find("Points: " + report["dates"][1]["tie_points"].dump()), std::string::npos) << text;
  }

  // The model as the fixed reference of the next date: date 3 lands where the full run puts it.
  const std::string manifest2 = writeManifest(dir.file("manifest2.csv"), {&survey.dates[1], &survey.dates[2]});
  const auto r2 = runVolchange(args({"register", manifest2, "-o", dir.file("out2"), "--import-colmap", out + "/d2/sparse"},
                                    fastOptions()));
  ASSERT_EQ(r2.exit_code, 0) << r2.err << r2.out;
  const auto report2 = nlohmann::json::parse(test::readText(dir.file("out2") + "/registration.json"));
  EXPECT_EQ(report2["dates"][1]["images_registered"].get<int>(), 12);
  EXPECT_TRUE(fs::exists(dir.file("out2") + "/d3/sparse/images.txt"));
}

// An image of nothing the others show (noise) among a date's images: the date is registered without it,
// and the user is told which image and why, on stderr and in registration.json; Ceres says nothing there.
TEST(RegisterCli, ImageThatMatchesNothingIsNamedWithItsReasonAndTheDateGoesOn) {
  const auto& survey = syntheticSurvey();
  test::TempDir dir;
  const std::string folder = dir.file("d1");
  fs::create_directories(folder);
  for (const auto& e : fs::directory_iterator(survey.dates[0].folder))
    if (e.path().extension() == ".png") fs::copy_file(e.path(), folder + "/" + e.path().filename().string());
  cv::Mat noise(480, 640, CV_8UC3);
  cv::RNG rng(5);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
  ASSERT_TRUE(cv::imwrite(folder + "/stray.png", noise));
  std::string priors = test::readText(survey.dates[0].priors_csv);
  priors += "stray.png,10,10,30,2\n";
  std::ofstream(dir.file("priors.csv")) << priors;
  std::ofstream(dir.file("manifest.csv")) << "date,images,priors\nd1," << folder << "," << dir.file("priors.csv") << "\n";
  const auto r = runVolchange(args({"register", dir.file("manifest.csv"), "-o", dir.file("out")}, fastOptions()));
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.err.find("warning: date d1: stray.png not registered: no matches"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("levenberg"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("CHOLMOD"), std::string::npos) << r.err;
  const auto report = nlohmann::json::parse(test::readText(dir.file("out") + "/registration.json"));
  const auto& d = report["dates"][0];
  EXPECT_EQ(d["images_given"].get<int>(), 13);
  EXPECT_EQ(d["images_registered"].get<int>(), 12);
  for (const auto& im : d["images"])
    if (im["name"] == "stray.png") {
      EXPECT_FALSE(im["registered"].get<bool>());
      EXPECT_EQ(im["note"].get<std::string>().rfind("no matches", 0), 0u) << im["note"];
    } else {
      EXPECT_TRUE(im["registered"].get<bool>()) << im["name"];
    }
}

TEST(RegisterCli, UnreadableImageIsAClearError) {
  const auto& survey = syntheticSurvey();
  test::TempDir dir;
  fs::create_directories(dir.file("bad"));
  for (const auto& e : fs::directory_iterator(survey.dates[0].folder)) fs::copy(e.path(), dir.file("bad") + "/" + e.path().filename().string());
  std::ofstream(dir.file("bad/img_99.png")) << "not an image";
  std::ofstream m(dir.file("manifest.csv"));
  m << "date,images,priors\nd1," << dir.file("bad") << "," << survey.dates[0].priors_csv << "\n";
  m.close();
  const auto r = runVolchange(args({"register", dir.file("manifest.csv"), "-o", dir.file("out")}, fastOptions()));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("img_99.png"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("cannot read this image"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir.file("out/registration.json")));
}

TEST(RegisterCli, ImagesWithoutGpsAndNoPriorsIsAClearError) {
  const auto& survey = syntheticSurvey();
  test::TempDir dir;
  const std::string manifest = writeManifest(dir.file("manifest.csv"), {&survey.dates[0]}, false);
  const auto r = runVolchange(args({"register", manifest, "-o", dir.file("out")}, fastOptions()));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no image of date d1 has GPS in its EXIF"), std::string::npos) << r.err;
}

TEST(ExifPriors, GpsWrittenAsACameraDoesIsReadBackToTheCentimetre) {
  test::TempDir dir;
  const cv::Mat img(48, 64, CV_8UC3, cv::Scalar(90, 120, 150));
  const std::string path = dir.file("exif.jpg");
  ASSERT_TRUE(cv::imwrite(path, img));
  writeExifGps(path, 47.3769123, -8.5417456, 512.25, 8.8, 640.0 / 13.2);
  const ExifInfo exif = readExif(path);
  ASSERT_TRUE(exif.has_gps);
  const LocalTangentFrame frame(47.377, -8.542, 500.0);
  const Eigen::Vector3d a = frame.toLocal(exif.latitude, exif.longitude, exif.altitude);
  const Eigen::Vector3d b = frame.toLocal(47.3769123, -8.5417456, 512.25);
  EXPECT_LT((a - b).norm(), 0.01);
  ASSERT_TRUE(exif.focal_px.has_value());
  EXPECT_NEAR(*exif.focal_px, 8.8 * 640.0 / 13.2, 0.5);
  const Eigen::Vector3d back = frame.toGeodetic(b);
  EXPECT_NEAR(back.x(), 47.3769123, 1e-9);
  EXPECT_NEAR(back.y(), -8.5417456, 1e-9);
  EXPECT_NEAR(back.z(), 512.25, 1e-4);
}

}  // namespace
}  // namespace volchange::registration
