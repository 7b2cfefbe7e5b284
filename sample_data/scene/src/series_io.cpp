// writeSeries / readSeries: DIR/manifest.csv, one cloud per date, DIR/truth.json and DIR/truth/*.u8.
#include <volchange/scene/demolition_scene.h>

#include <volchange/common/atomic_file.h>
#include <volchange/common/cloud_io.h>
#include <volchange/common/error.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

namespace volchange::scene {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kFormat = "volchange-scene-truth 1";

void writeBytes(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  writeFileAtomically(path, [&](std::ostream& out) {
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  });
}

std::vector<std::uint8_t> readBytes(const std::string& path, std::size_t expected) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, "", "cannot open the label file");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() != expected)
    throw FileError(path, "", "holds " + std::to_string(bytes.size()) + " labels, the cloud has " +
                                  std::to_string(expected) + " points");
  return bytes;
}

json matrixJson(const Eigen::Matrix4d& m) {
  json rows = json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return rows;
}

Eigen::Matrix4d matrixFromJson(const json& j) {
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = j.at(r).at(c).get<double>();
  return m;
}

json vectorJson(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
Eigen::Vector3d vectorFromJson(const json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}

std::size_t countOnes(const std::vector<std::uint8_t>& v) {
  std::size_t n = 0;
  for (const auto x : v) n += x != 0;
  return n;
}

json optionsJson(const SceneOptions& o) {
  return {{"seed", o.seed},
          {"dates", o.dates},
          {"point_spacing", o.point_spacing},
          {"noise_sigma", o.noise_sigma},
          {"hole_fraction", o.hole_fraction},
          {"outlier_fraction", o.outlier_fraction},
          {"vegetation", o.vegetation},
          {"registration_residual", o.registration_residual},
          {"origin", vectorJson(o.origin)},
          {"scale", o.scale},
          {"facade_density", o.facade_density},
          {"crown_sway", o.crown_sway},
          {"first_date", o.first_date}};
}

SceneOptions optionsFromJson(const json& j) {
  SceneOptions o;
  o.seed = j.at("seed").get<std::uint32_t>();
  o.dates = j.at("dates").get<int>();
  o.point_spacing = j.at("point_spacing").get<double>();
  o.noise_sigma = j.at("noise_sigma").get<double>();
  o.hole_fraction = j.at("hole_fraction").get<double>();
  o.outlier_fraction = j.at("outlier_fraction").get<double>();
  o.vegetation = j.at("vegetation").get<bool>();
  o.registration_residual = j.at("registration_residual").get<double>();
  o.origin = vectorFromJson(j.at("origin"));
  o.scale = j.at("scale").get<double>();
  o.facade_density = j.at("facade_density").get<double>();
  o.crown_sway = j.at("crown_sway").get<double>();
  o.first_date = j.at("first_date").get<std::string>();
  return o;
}

std::string labelName(const Series& s, const IntervalTruth& t, const char* which) {
  return "truth/" + s.dates[static_cast<std::size_t>(t.from)].date + "_" + s.dates[static_cast<std::size_t>(t.to)].date +
         "." + which + ".u8";
}

}  // namespace

void writeSeries(const Series& series, const std::string& dir, const std::string& cloud_extension) {
  if (series.dates.empty()) throw Error("writeSeries: the series has no dates");
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "truth", ec);
  if (ec) throw FileError(dir, "", "cannot create the folder: " + ec.message());

  json truth;
  truth["format"] = kFormat;
  truth["origin"] = vectorJson(series.origin);
  truth["shift"] = vectorJson(series.dates.front().cloud.shift);
  truth["options"] = optionsJson(series.options);
  truth["labels"] =
      "one uint8 per point of the cloud, in cloud order: 1 = changed, 0 = unchanged (see sample_data/README.md)";
  truth["classes"] = "one uint8 per point: 0 ground, 1 building, 2 neighbour_building, 3 vehicle, 4 container, "
                     "5 rubble, 6 vegetation, 7 outlier";
  std::ostringstream manifest;
  manifest << "date,path\n";
  json dates = json::array();
  for (const SurveyDate& d : series.dates) {
    if (d.point_class.size() != d.cloud.size())
      throw Error("writeSeries: date " + d.date + " has " + std::to_string(d.point_class.size()) +
                  " point classes for " + std::to_string(d.cloud.size()) + " points");
    const std::string cloud = d.date + "." + cloud_extension;
    const std::string classes = "truth/" + d.date + ".class.u8";
    writeCloud((fs::path(dir) / cloud).string(), d.cloud);
    writeBytes((fs::path(dir) / classes).string(), d.point_class);
    manifest << d.date << ',' << cloud << '\n';
    json counts = json::object();
    for (int c = 0; c <= static_cast<int>(PointClass::Outlier); ++c) {
      std::size_t n = 0;
      for (const auto x : d.point_class) n += x == c;
      counts[pointClassName(static_cast<PointClass>(c))] = n;
    }
    dates.push_back({{"date", d.date},
                     {"path", cloud},
                     {"points", d.cloud.size()},
                     {"classes", classes},
                     {"class_counts", counts},
                     {"registration_error", matrixJson(d.registration_error)}});
  }
  truth["dates"] = dates;
  json intervals = json::array();
  for (const IntervalTruth& t : series.intervals) {
    const auto& ref = series.dates.at(static_cast<std::size_t>(t.from));
    const auto& tgt = series.dates.at(static_cast<std::size_t>(t.to));
    if (t.reference_changed.size() != ref.cloud.size() || t.target_changed.size() != tgt.cloud.size())
      throw Error("writeSeries: interval " + ref.date + " -> " + tgt.date + " has labels that do not match its clouds");
    const std::string ref_labels = labelName(series, t, "reference"), tgt_labels = labelName(series, t, "target");
    writeBytes((fs::path(dir) / ref_labels).string(), t.reference_changed);
    writeBytes((fs::path(dir) / tgt_labels).string(), t.target_changed);
    intervals.push_back({{"from", ref.date},
                         {"to", tgt.date},
                         {"from_index", t.from},
                         {"to_index", t.to},
                         {"days", t.days},
                         {"removed_m3", t.removed_m3},
                         {"added_m3", t.added_m3},
                         {"tau", t.tau},
                         {"reference_points", ref.cloud.size()},
                         {"target_points", tgt.cloud.size()},
                         {"reference_changed", countOnes(t.reference_changed)},
                         {"target_changed", countOnes(t.target_changed)},
                         {"reference_labels", ref_labels},
                         {"target_labels", tgt_labels}});
  }
  truth["intervals"] = intervals;
  const std::string text = truth.dump(2) + "\n";
  writeFileAtomically((fs::path(dir) / "truth.json").string(), [&](std::ostream& out) { out << text; });
  const std::string manifest_text = manifest.str();
  writeFileAtomically((fs::path(dir) / "manifest.csv").string(), [&](std::ostream& out) { out << manifest_text; });
}

Series readSeries(const std::string& dir) {
  const fs::path root(dir);
  const std::string truth_path = (root / "truth.json").string();
  std::ifstream in(truth_path);
  if (!in) throw FileError(truth_path, "", "cannot open (is this a folder written by writeSeries?)");
  json truth;
  try {
    in >> truth;
  } catch (const json::exception& e) {
    throw FileError(truth_path, "", std::string("not valid JSON: ") + e.what());
  }
  Series series;
  try {
    if (truth.at("format").get<std::string>() != kFormat)
      throw FileError(truth_path, "format", "expected '" + std::string(kFormat) + "'");
    series.origin = vectorFromJson(truth.at("origin"));
    series.options = optionsFromJson(truth.at("options"));
    ReadOptions read;
    read.shift = ShiftPolicy::fixed(vectorFromJson(truth.at("shift")));
    for (const json& d : truth.at("dates")) {
      SurveyDate date;
      date.date = d.at("date").get<std::string>();
      date.cloud = readCloud((root / d.at("path").get<std::string>()).string(), read);
      if (date.cloud.size() != d.at("points").get<std::size_t>())
        throw FileError(truth_path, "date " + date.date, "the cloud has " + std::to_string(date.cloud.size()) +
                                                            " points, truth.json says " +
                                                            std::to_string(d.at("points").get<std::size_t>()));
      date.point_class = readBytes((root / d.at("classes").get<std::string>()).string(), date.cloud.size());
      date.registration_error = matrixFromJson(d.at("registration_error"));
      series.dates.push_back(std::move(date));
    }
    for (const json& j : truth.at("intervals")) {
      IntervalTruth t;
      t.from = j.at("from_index").get<int>();
      t.to = j.at("to_index").get<int>();
      if (t.from < 0 || t.to != t.from + 1 || t.to >= static_cast<int>(series.dates.size()))
        throw FileError(truth_path, "intervals", "from_index/to_index " + std::to_string(t.from) + "/" +
                                                     std::to_string(t.to) + " do not name consecutive dates");
      t.days = j.at("days").get<int>();
      t.removed_m3 = j.at("removed_m3").get<double>();
      t.added_m3 = j.at("added_m3").get<double>();
      t.tau = j.at("tau").get<double>();
      t.reference_changed = readBytes((root / j.at("reference_labels").get<std::string>()).string(),
                                      series.dates[static_cast<std::size_t>(t.from)].cloud.size());
      t.target_changed = readBytes((root / j.at("target_labels").get<std::string>()).string(),
                                   series.dates[static_cast<std::size_t>(t.to)].cloud.size());
      series.intervals.push_back(std::move(t));
    }
  } catch (const json::exception& e) {
    throw FileError(truth_path, "", std::string("missing or malformed entry: ") + e.what());
  }
  return series;
}

}  // namespace volchange::scene
