#include <volchange/registration/accuracy_report.h>

#include <volchange/common/atomic_file.h>
#include <volchange/common/cloud_io.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>

namespace volchange::registration {

namespace {

nlohmann::json statsJson(const DistanceStatistics& d) {
  return {{"count", d.count}, {"mean", d.mean}, {"std", d.std}, {"median", d.median}, {"p95", d.p95},
          {"rms", d.rms},     {"min", d.min},   {"max", d.max}};
}

double absQuantile(const std::vector<double>& distances, double q) {
  std::vector<double> a;
  for (double d : distances)
    if (std::isfinite(d)) a.push_back(std::abs(d));
  if (a.empty()) return 0.0;
  const auto k = a.begin() + std::ptrdiff_t(q * double(a.size() - 1));
  std::nth_element(a.begin(), k, a.end());
  return *k;
}

}  // namespace

void writeAccuracyJson(const std::string& path, const PointToPlaneAccuracy::Summary& s) {
  nlohmann::json j;
  j["points"] = s.points;
  j["measured"] = s.measured;
  j["outside"] = s.outside;
  j["signed"] = statsJson(s.signed_distance);
  j["absolute"] = statsJson(s.absolute_distance);
  j["offset_removed"] = s.offset_removed;
  if (s.offset_removed) {
    const Eigen::Vector3d e = s.offset.eulerAnglesDegrees();
    j["offset"] = {{"translation", {s.offset.translation.x(), s.offset.translation.y(), s.offset.translation.z()}},
                   {"rotation_degrees", {{"roll", e.x()}, {"pitch", e.y()}, {"yaw", e.z()}}}};
  }
  writeFileAtomically(path, [&](std::ostream& out) { out << std::setprecision(12) << j.dump(2) << "\n"; });
}

void writeErrorMap(const std::string& path, const PointCloud& cloud, const std::vector<double>& distances,
                   double saturation) {
  PointCloud out = cloud;
  if (!(saturation > 0.0)) saturation = absQuantile(distances, 0.95);
  if (!(saturation > 0.0)) saturation = 1e-3;
  ScalarField& d = out.addField("distance", FieldType::Float32);
  ScalarField& r = out.addField("red", FieldType::UInt8);
  ScalarField& g = out.addField("green", FieldType::UInt8);
  ScalarField& b = out.addField("blue", FieldType::UInt8);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const double x = i < distances.size() ? distances[i] : std::numeric_limits<double>::quiet_NaN();
    d.values[i] = x;
    if (!std::isfinite(x)) {
      r.values[i] = g.values[i] = b.values[i] = 128;
      continue;
    }
    // Diverging ramp: white at zero, so the eye goes to where the distance is large.
    const double t = std::clamp(x / saturation, -1.0, 1.0);
    const double fade = std::round(255.0 * (1.0 - std::abs(t)));
    r.values[i] = t < 0.0 ? fade : 255.0;
    g.values[i] = fade;
    b.values[i] = t > 0.0 ? fade : 255.0;
  }
  writeCloud(path, out);
}

void writeHistogramSvg(const std::string& path, const std::vector<double>& distances,
                       const PointToPlaneAccuracy::Summary& s, int bins) {
  bins = std::max(bins, 1);
  double range = absQuantile(distances, 0.99);
  if (!(range > 0.0)) range = 1e-3;
  std::vector<std::size_t> count(bins, 0);
  for (double d : distances) {
    if (!std::isfinite(d) || std::abs(d) > range) continue;
    const int k = std::min(bins - 1, int((d + range) / (2.0 * range) * bins));
    ++count[k];
  }
  const std::size_t top = std::max<std::size_t>(1, *std::max_element(count.begin(), count.end()));
  const double w = 640, h = 360, left = 50, bottom = 300, plot_w = 560, plot_h = 260;
  writeFileAtomically(path, [&](std::ostream& out) {
    out << std::fixed << std::setprecision(2);
    out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h << "\" viewBox=\"0 0 " << w
        << " " << h << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
        << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    const double bw = plot_w / bins;
    for (int k = 0; k < bins; ++k) {
      const double bh = plot_h * double(count[k]) / double(top);
      out << "<rect x=\"" << left + k * bw << "\" y=\"" << bottom - bh << "\" width=\"" << bw * 0.9 << "\" height=\""
          << bh << "\" fill=\"#4477aa\"/>\n";
    }
    out << "<line x1=\"" << left << "\" y1=\"" << bottom << "\" x2=\"" << left + plot_w << "\" y2=\"" << bottom
        << "\" stroke=\"black\"/>\n";
    out << "<line x1=\"" << left + plot_w / 2 << "\" y1=\"" << bottom << "\" x2=\"" << left + plot_w / 2 << "\" y2=\""
        << bottom - plot_h << "\" stroke=\"#999\" stroke-dasharray=\"4\"/>\n";
    out << std::setprecision(4);
    out << "<text x=\"" << left << "\" y=\"" << bottom + 16 << "\">" << -range << " m</text>\n"
        << "<text x=\"" << left + plot_w / 2 - 10 << "\" y=\"" << bottom + 16 << "\">0</text>\n"
        << "<text x=\"" << left + plot_w - 50 << "\" y=\"" << bottom + 16 << "\">" << range << " m</text>\n"
        << "<text x=\"" << left << "\" y=\"" << 24 << "\">point-to-plane distance: n = " << s.measured << ", mean "
        << s.signed_distance.mean << " m, std " << s.signed_distance.std << " m, RMS " << s.signed_distance.rms
        << " m</text>\n"
        << "<text x=\"" << left << "\" y=\"" << bottom + 40 << "\">peak bin " << top << " points; |d| median "
        << s.absolute_distance.median << " m, p95 " << s.absolute_distance.p95 << " m</text>\n"
        << "</svg>\n";
  });
}

}  // namespace volchange::registration
