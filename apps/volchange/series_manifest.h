#pragma once
// The manifest of a survey series: a CSV `date,path`, one line per survey date.

#include <string>
#include <vector>

namespace volchange::cli {

struct SurveyEntry {
  std::string date;  ///< ISO yyyy-mm-dd
  long day = 0;      ///< days since 1970-01-01
  std::string path;  ///< resolved against the manifest's folder
};

/// Reads MANIFEST: header `date,path`, then `yyyy-mm-dd,path` lines (blank lines and lines starting with
/// '#' skipped; paths may be quoted). Dates must be valid and strictly increasing, at least two of them.
/// Throws FileError naming the line on anything else.
std::vector<SurveyEntry> readManifest(const std::string& manifest_path);

/// Days since 1970-01-01 of an ISO date; false when \p iso is not a valid yyyy-mm-dd date.
bool parseIsoDate(const std::string& iso, long* day);

}  // namespace volchange::cli
