#include <volchange/registration/registration_manifest.h>

#include <volchange/common/error.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace fs = std::filesystem;

namespace volchange::registration {

namespace {
std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  const auto e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}
}  // namespace

std::vector<ManifestDate> readManifest(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw FileError(path, "", "cannot open the manifest");
  const fs::path base = fs::absolute(path).parent_path();
  std::string line;
  if (!std::getline(in, line) || trim(line) != "date,images,priors")
    throw FileError(path, "line 1", "expected the header date,images,priors");
  std::vector<ManifestDate> out;
  std::set<std::string> names;
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (trim(line).empty()) continue;
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream s(line);
    while (std::getline(s, cell, ',')) cells.push_back(trim(cell));
    if (cells.size() == 2) cells.emplace_back();
    const std::string where = "line " + std::to_string(number);
    if (cells.size() != 3 || cells[0].empty() || cells[1].empty())
      throw FileError(path, where, "expected date,images[,priors]");
    if (!names.insert(cells[0]).second) throw FileError(path, where, "date '" + cells[0] + "' is listed twice");
    if (cells[0].find_first_of("/\\") != std::string::npos)
      throw FileError(path, where, "a date name becomes a folder name: no '/' or '\\' in '" + cells[0] + "'");
    ManifestDate d;
    d.name = cells[0];
    d.images_folder = (base / cells[1]).lexically_normal().string();
    if (!fs::is_directory(d.images_folder)) throw FileError(path, where, "no image folder " + d.images_folder);
    if (!cells[2].empty()) {
      d.priors_csv = (base / cells[2]).lexically_normal().string();
      if (!fs::is_regular_file(d.priors_csv)) throw FileError(path, where, "no priors file " + d.priors_csv);
    }
    out.push_back(std::move(d));
  }
  if (out.empty()) throw FileError(path, "", "the manifest lists no date");
  return out;
}

std::vector<std::string> listImages(const std::string& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) throw FileError(folder, "", "not a folder");
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(folder)) {
    if (!e.is_regular_file()) continue;
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext == ".jpg" || ext == ".jpeg" || ext == ".png" || ext == ".tif" || ext == ".tiff") out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  if (out.empty()) throw FileError(folder, "", "no image (jpg, jpeg, png, tif, tiff) in this folder");
  return out;
}

}  // namespace volchange::registration
