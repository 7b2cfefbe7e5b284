#include "series_manifest.h"

#include <volchange/common/error.h>

#include <filesystem>
#include <fstream>

namespace volchange::cli {

namespace {
std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return {};
  const auto b = s.find_last_not_of(" \t\r\n");
  std::string t = s.substr(a, b - a + 1);
  if (t.size() >= 2 && t.front() == '"' && t.back() == '"') t = t.substr(1, t.size() - 2);
  return t;
}
}  // namespace

bool parseIsoDate(const std::string& iso, long* day) {
  if (iso.size() != 10 || iso[4] != '-' || iso[7] != '-') return false;
  for (int i : {0, 1, 2, 3, 5, 6, 8, 9})
    if (iso[i] < '0' || iso[i] > '9') return false;
  const int y = std::stoi(iso.substr(0, 4)), m = std::stoi(iso.substr(5, 2)), d = std::stoi(iso.substr(8, 2));
  static const int kDays[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
  if (m < 1 || m > 12 || d < 1 || d > kDays[m - 1] + (m == 2 && leap ? 1 : 0)) return false;
  // Days from civil (H. Hinnant's algorithm), proleptic Gregorian.
  const int yy = y - (m <= 2 ? 1 : 0);
  const int era = yy / 400;
  const int yoe = yy - era * 400;
  const int doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const int doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  *day = static_cast<long>(era) * 146097 + doe - 719468;
  return true;
}

std::vector<SurveyEntry> readManifest(const std::string& manifest_path) {
  std::ifstream in(manifest_path);
  if (!in) throw FileError(manifest_path, "", "cannot open the manifest");
  const std::filesystem::path base = std::filesystem::path(manifest_path).parent_path();
  std::vector<SurveyEntry> entries;
  std::string line;
  int number = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++number;
    const std::string where = "line " + std::to_string(number);
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const auto comma = t.find(',');
    if (comma == std::string::npos)
      throw FileError(manifest_path, where, "expected 'date,path', found '" + t + "'");
    const std::string first = trim(t.substr(0, comma)), second = trim(t.substr(comma + 1));
    if (!header) {
      if (first != "date" || second != "path")
        throw FileError(manifest_path, where, "the header must be 'date,path', found '" + t + "'");
      header = true;
      continue;
    }
    SurveyEntry e;
    e.date = first;
    if (!parseIsoDate(first, &e.day))
      throw FileError(manifest_path, where, "'" + first + "' is not an ISO date (yyyy-mm-dd)");
    if (second.empty()) throw FileError(manifest_path, where, "the path is empty");
    const std::filesystem::path p(second);
    e.path = (p.is_absolute() ? p : base / p).lexically_normal().string();
    if (!entries.empty() && e.day <= entries.back().day)
      throw FileError(manifest_path, where, "dates must increase: " + e.date + " follows " + entries.back().date);
    entries.push_back(e);
  }
  if (!header) throw FileError(manifest_path, "", "empty manifest: expected the header 'date,path'");
  if (entries.size() < 2) throw FileError(manifest_path, "", "a series needs at least two dates");
  return entries;
}

}  // namespace volchange::cli
