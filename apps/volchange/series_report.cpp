#include "series_report.h"

#include "series_manifest.h"

#include <volchange/common/atomic_file.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <sstream>

namespace volchange::cli {

void writeVolumesCsv(const std::string& path, const std::vector<IntervalVolume>& intervals) {
  writeFileAtomically(path, [&](std::ostream& out) {
    out << "from,to,days,removed_m3,added_m3,cumulative_removed_m3,removed_m3_per_day,removed_m3_lo95,"
           "removed_m3_hi95,added_m3_lo95,added_m3_hi95,cumulative_removed_m3_lo95,cumulative_removed_m3_hi95\n";
    char line[512];
    for (const auto& v : intervals) {
      std::snprintf(line, sizeof line, "%s,%s,%ld,%.3f,%.3f,%.3f,%.4f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f\n", v.from.c_str(),
                    v.to.c_str(), v.days, v.removed_m3, v.added_m3, v.cumulative_removed_m3, v.removed_m3_per_day,
                    v.removed.lo95(), v.removed.hi95(), v.added.lo95(), v.added.hi95(), v.cumulative_removed.lo95(),
                    v.cumulative_removed.hi95());
      out << line;
    }
  });
}

void writeVolumesJson(const std::string& path, const std::vector<IntervalVolume>& intervals,
                      double series_leaf_size_m) {
  nlohmann::json list = nlohmann::json::array();
  double removed = 0.0, added = 0.0;
  long days = 0;
  const auto ci95 = [](const VolumeInterval& i) { return nlohmann::json{i.lo95(), i.hi95()}; };
  std::vector<VolumeInterval> removed_parts, added_parts;
  for (const auto& v : intervals) {
    list.push_back({{"from", v.from}, {"to", v.to}, {"days", v.days}, {"removed_m3", v.removed_m3},
                    {"added_m3", v.added_m3}, {"cumulative_removed_m3", v.cumulative_removed_m3},
                    {"removed_m3_per_day", v.removed_m3_per_day}, {"leaf_size_m", v.leaf_size_m},
                    {"removed_m3_ci95", ci95(v.removed)}, {"added_m3_ci95", ci95(v.added)},
                    {"removed_m3_sigma", v.removed.sigma_m3()}, {"added_m3_sigma", v.added.sigma_m3()},
                    {"cumulative_removed_m3_ci95", ci95(v.cumulative_removed)}});
    removed += v.removed_m3;
    added += v.added_m3;
    days += v.days;
    removed_parts.push_back(v.removed);
    added_parts.push_back(v.added);
  }
  const nlohmann::json doc = {
      {"intervals", list},
      {"leaf_size_m", series_leaf_size_m > 0.0 ? nlohmann::json(series_leaf_size_m) : nlohmann::json(nullptr)},
      {"totals",
       {{"from", intervals.empty() ? "" : intervals.front().from}, {"to", intervals.empty() ? "" : intervals.back().to},
        {"days", days}, {"removed_m3", removed}, {"added_m3", added},
        {"removed_m3_per_day", days > 0 ? removed / days : 0.0},
        {"removed_m3_ci95", ci95(VolumeInterval::sum(removed_parts))},
        {"added_m3_ci95", ci95(VolumeInterval::sum(added_parts))}}}};
  writeFileAtomically(path, [&](std::ostream& out) { out << doc.dump(2) << "\n"; });
}

namespace {

/// A round tick step (1, 2 or 5 x 10^k) giving about \p ticks ticks up to \p max.
double niceStep(double max, int ticks) {
  if (!(max > 0.0)) return 1.0;
  const double raw = max / ticks, mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (raw <= m * mag) return m * mag;
  return 10.0 * mag;
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, std::abs(v) >= 100 || v == std::floor(v) ? "%.0f" : "%.1f", v);
  return buf;
}

}  // namespace

void writeVolumesSvg(const std::string& path, const std::vector<IntervalVolume>& intervals) {
  const double W = 860, H = 500, left = 90, right = 90, top = 60, bottom = 90;
  const double pw = W - left - right, ph = H - top - bottom;
  long first_day = 0, last_day = 1;
  if (!intervals.empty()) {
    parseIsoDate(intervals.front().from, &first_day);
    parseIsoDate(intervals.back().to, &last_day);
  }
  const double span = std::max<long>(1, last_day - first_day);
  double max_cum = 0.0, max_rate = 0.0;
  for (const auto& v : intervals)
    max_cum = std::max(max_cum, v.cumulative_removed.hi95()), max_rate = std::max(max_rate, v.removed_m3_per_day);
  const double cum_step = niceStep(max_cum, 5), rate_step = niceStep(max_rate, 5);
  const double cum_top = std::max(cum_step, std::ceil(max_cum / cum_step) * cum_step);
  const double rate_top = std::max(rate_step, std::ceil(max_rate / rate_step) * rate_step);
  auto X = [&](const std::string& date) {
    long d = first_day;
    parseIsoDate(date, &d);
    return left + pw * (d - first_day) / span;
  };
  auto Ycum = [&](double v) { return top + ph * (1.0 - v / cum_top); };
  auto Yrate = [&](double v) { return top + ph * (1.0 - v / rate_top); };

  std::ostringstream s;
  s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 " << W
    << " " << H << "\" font-family=\"Helvetica, Arial, sans-serif\" font-size=\"13\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<text x=\"" << W / 2 << "\" y=\"28\" text-anchor=\"middle\" font-size=\"16\" font-weight=\"bold\">"
    << "Removed volume over the survey dates</text>\n";
  // Daily rate: one bar per interval, spanning it (right axis).
  for (const auto& v : intervals) {
    const double x0 = X(v.from), x1 = X(v.to), y = Yrate(v.removed_m3_per_day);
    s << "<rect x=\"" << x0 + 2 << "\" y=\"" << y << "\" width=\"" << std::max(1.0, x1 - x0 - 4) << "\" height=\""
      << top + ph - y << "\" fill=\"#9ecae1\" stroke=\"#3182bd\"/>\n";
  }
  // Grid and left axis (cumulative).
  for (double t = 0; t <= cum_top + 1e-9; t += cum_step) {
    s << "<line x1=\"" << left << "\" x2=\"" << left + pw << "\" y1=\"" << Ycum(t) << "\" y2=\"" << Ycum(t)
      << "\" stroke=\"#dddddd\"/>\n"
      << "<text x=\"" << left - 8 << "\" y=\"" << Ycum(t) + 4 << "\" text-anchor=\"end\" fill=\"#b2182b\">" << number(t)
      << "</text>\n";
  }
  for (double t = 0; t <= rate_top + 1e-9; t += rate_step)
    s << "<text x=\"" << left + pw + 8 << "\" y=\"" << Yrate(t) + 4 << "\" fill=\"#3182bd\">" << number(t) << "</text>\n";
  s << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << pw << "\" height=\"" << ph
    << "\" fill=\"none\" stroke=\"black\"/>\n";
  // Cumulative removed: its 95% interval as a band from (first date, 0) through each interval's end, then a
  // line through the estimates.
  if (!intervals.empty()) {
    s << "<polygon fill=\"#b2182b\" fill-opacity=\"0.18\" stroke=\"none\" points=\"" << X(intervals.front().from) << ","
      << Ycum(0);
    for (const auto& v : intervals) s << " " << X(v.to) << "," << Ycum(v.cumulative_removed.hi95());
    for (auto v = intervals.rbegin(); v != intervals.rend(); ++v) s << " " << X(v->to) << "," << Ycum(v->cumulative_removed.lo95());
    s << "\"/>\n";
    s << "<polyline fill=\"none\" stroke=\"#b2182b\" stroke-width=\"2.5\" points=\"" << X(intervals.front().from) << ","
      << Ycum(0);
    for (const auto& v : intervals) s << " " << X(v.to) << "," << Ycum(v.cumulative_removed_m3);
    s << "\"/>\n<circle cx=\"" << X(intervals.front().from) << "\" cy=\"" << Ycum(0) << "\" r=\"4\" fill=\"#b2182b\"/>\n";
    for (const auto& v : intervals)
      s << "<circle cx=\"" << X(v.to) << "\" cy=\"" << Ycum(v.cumulative_removed_m3) << "\" r=\"4\" fill=\"#b2182b\"/>\n";
  }
  // Date ticks.
  std::vector<std::string> dates;
  if (!intervals.empty()) dates.push_back(intervals.front().from);
  for (const auto& v : intervals) dates.push_back(v.to);
  for (const auto& d : dates) {
    const double x = X(d);
    s << "<line x1=\"" << x << "\" x2=\"" << x << "\" y1=\"" << top + ph << "\" y2=\"" << top + ph + 6
      << "\" stroke=\"black\"/>\n"
      << "<text x=\"" << x << "\" y=\"" << top + ph + 20 << "\" text-anchor=\"end\" transform=\"rotate(-30 " << x << " "
      << top + ph + 20 << ")\">" << d << "</text>\n";
  }
  s << "<text x=\"" << left + pw / 2 << "\" y=\"" << H - 12 << "\" text-anchor=\"middle\">survey date</text>\n"
    << "<text x=\"22\" y=\"" << top + ph / 2 << "\" text-anchor=\"middle\" fill=\"#b2182b\" transform=\"rotate(-90 22 "
    << top + ph / 2 << ")\">cumulative removed volume (m&#179;)</text>\n"
    << "<text x=\"" << W - 22 << "\" y=\"" << top + ph / 2 << "\" text-anchor=\"middle\" fill=\"#3182bd\" transform=\"rotate(90 "
    << W - 22 << " " << top + ph / 2 << ")\">removal rate (m&#179;/day)</text>\n";
  // Legend.
  const double lx = left + 12, ly = top + 14;
  s << "<rect x=\"" << lx - 6 << "\" y=\"" << ly - 12 << "\" width=\"290\" height=\"44\" fill=\"white\" stroke=\"#999\"/>\n"
    << "<rect x=\"" << lx << "\" y=\"" << ly - 5 << "\" width=\"24\" height=\"10\" fill=\"#b2182b\" fill-opacity=\"0.18\"/>"
    << "<line x1=\"" << lx << "\" x2=\"" << lx + 24 << "\" y1=\"" << ly << "\" y2=\"" << ly
    << "\" stroke=\"#b2182b\" stroke-width=\"2.5\"/><text x=\"" << lx + 32 << "\" y=\"" << ly + 4
    << "\">cumulative removed and its 95% interval (left)</text>\n"
    << "<rect x=\"" << lx << "\" y=\"" << ly + 13 << "\" width=\"24\" height=\"10\" fill=\"#9ecae1\" stroke=\"#3182bd\"/>"
    << "<text x=\"" << lx + 32 << "\" y=\"" << ly + 22 << "\">removed per day, per interval (right)</text>\n"
    << "</svg>\n";
  writeFileAtomically(path, [&](std::ostream& out) { out << s.str(); });
}

std::string volumesTable(const std::vector<IntervalVolume>& intervals) {
  std::ostringstream s;
  char line[256];
  std::snprintf(line, sizeof line, "%-10s  %-10s  %5s  %12s  %21s  %12s  %21s  %14s  %12s\n", "from", "to", "days",
                "removed_m3", "removed_95%", "added_m3", "added_95%", "cum_removed_m3", "removed/day");
  s << line;
  const auto range = [](const VolumeInterval& i) {
    char r[64];
    std::snprintf(r, sizeof r, "%.2f-%.2f", i.lo95(), i.hi95());
    return std::string(r);
  };
  for (const auto& v : intervals) {
    std::snprintf(line, sizeof line, "%-10s  %-10s  %5ld  %12.2f  %21s  %12.2f  %21s  %14.2f  %12.3f\n", v.from.c_str(),
                  v.to.c_str(), v.days, v.removed_m3, range(v.removed).c_str(), v.added_m3, range(v.added).c_str(),
                  v.cumulative_removed_m3, v.removed_m3_per_day);
    s << line;
  }
  return s.str();
}

}  // namespace volchange::cli
