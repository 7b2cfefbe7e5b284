#include <volchange/registration/image_priors.h>

#include <volchange/common/error.h>

#include <exiv2/exiv2.hpp>

#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

namespace volchange::registration {

namespace {

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream s(line);
  while (std::getline(s, cell, ',')) {
    const auto b = cell.find_first_not_of(" \t\r");
    const auto e = cell.find_last_not_of(" \t\r");
    out.push_back(b == std::string::npos ? std::string() : cell.substr(b, e - b + 1));
  }
  return out;
}

double parseNumber(const std::string& text, const std::string& path, int line, const std::string& column) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw FileError(path, "line " + std::to_string(line), "column " + column + ": '" + text + "' is not a number");
}

constexpr double kA = 6378137.0;             // WGS84 semi-major axis
constexpr double kE2 = 6.69437999014e-3;     // first eccentricity squared

Eigen::Vector3d geodeticToEcef(double lat_deg, double lon_deg, double h) {
  const double lat = lat_deg * M_PI / 180.0, lon = lon_deg * M_PI / 180.0;
  const double n = kA / std::sqrt(1.0 - kE2 * std::sin(lat) * std::sin(lat));
  return {(n + h) * std::cos(lat) * std::cos(lon), (n + h) * std::cos(lat) * std::sin(lon),
          (n * (1.0 - kE2) + h) * std::sin(lat)};
}

// EXIF GPS coordinates are three rationals: degrees, minutes, seconds.
std::optional<double> dms(const Exiv2::ExifData& exif, const char* key, const char* ref_key, char negative_ref) {
  const auto it = exif.findKey(Exiv2::ExifKey(key));
  if (it == exif.end() || it->count() < 3) return std::nullopt;
  double v = it->toFloat(0) + it->toFloat(1) / 60.0 + it->toFloat(2) / 3600.0;
  const auto ref = exif.findKey(Exiv2::ExifKey(ref_key));
  if (ref != exif.end() && !ref->toString().empty() && ref->toString()[0] == negative_ref) v = -v;
  return std::isfinite(v) ? std::optional<double>(v) : std::nullopt;
}

std::optional<double> number(const Exiv2::ExifData& exif, const char* key) {
  const auto it = exif.findKey(Exiv2::ExifKey(key));
  if (it == exif.end() || it->count() < 1) return std::nullopt;
  const double v = it->toFloat(0);
  return std::isfinite(v) && v > 0.0 ? std::optional<double>(v) : std::nullopt;
}

}  // namespace

std::map<std::string, PositionPrior> readPriorsCsv(const std::string& path, double default_sigma_m) {
  std::ifstream in(path);
  if (!in) throw FileError(path, "", "cannot open the priors file");
  std::string line;
  if (!std::getline(in, line)) throw FileError(path, "line 1", "empty file: expected header image,x,y,z[,sigma_m]");
  const auto header = splitCsv(line);
  if (header.size() < 4 || header[0] != "image" || header[1] != "x" || header[2] != "y" || header[3] != "z" ||
      (header.size() > 4 && header[4] != "sigma_m"))
    throw FileError(path, "line 1", "expected header image,x,y,z[,sigma_m], found '" + line + "'");
  std::map<std::string, PositionPrior> out;
  int number_of_line = 1;
  while (std::getline(in, line)) {
    ++number_of_line;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto cells = splitCsv(line);
    if (cells.size() < 4 || cells.size() > header.size())
      throw FileError(path, "line " + std::to_string(number_of_line),
                      "expected " + std::to_string(header.size()) + " columns, found " + std::to_string(cells.size()));
    PositionPrior p;
    p.centre = {parseNumber(cells[1], path, number_of_line, "x"), parseNumber(cells[2], path, number_of_line, "y"),
                parseNumber(cells[3], path, number_of_line, "z")};
    p.sigma_m = cells.size() > 4 && !cells[4].empty() ? parseNumber(cells[4], path, number_of_line, "sigma_m")
                                                      : default_sigma_m;
    if (!(p.sigma_m > 0.0))
      throw FileError(path, "line " + std::to_string(number_of_line), "sigma_m must be positive");
    p.valid = true;
    if (!out.emplace(cells[0], p).second)
      throw FileError(path, "line " + std::to_string(number_of_line), "image '" + cells[0] + "' is listed twice");
  }
  return out;
}

ExifInfo readExif(const std::string& path) {
  ExifInfo info;
  Exiv2::Image::AutoPtr image;
  try {
    image = Exiv2::ImageFactory::open(path);
    image->readMetadata();
  } catch (const Exiv2::AnyError& e) {
    throw FileError(path, "", std::string("cannot read this image (") + e.what() + ")");
  }
  const Exiv2::ExifData& exif = image->exifData();
  if (exif.empty()) return info;
  const auto lat = dms(exif, "Exif.GPSInfo.GPSLatitude", "Exif.GPSInfo.GPSLatitudeRef", 'S');
  const auto lon = dms(exif, "Exif.GPSInfo.GPSLongitude", "Exif.GPSInfo.GPSLongitudeRef", 'W');
  if (lat && lon) {
    info.has_gps = true;
    info.latitude = *lat;
    info.longitude = *lon;
    const auto alt_it = exif.findKey(Exiv2::ExifKey("Exif.GPSInfo.GPSAltitude"));
    if (alt_it != exif.end() && alt_it->count() > 0) {
      info.altitude = alt_it->toFloat(0);
      const auto ref = exif.findKey(Exiv2::ExifKey("Exif.GPSInfo.GPSAltitudeRef"));
      if (ref != exif.end() && ref->count() > 0 && ref->toLong(0) == 1) info.altitude = -info.altitude;
    }
  }
  const auto focal_mm = number(exif, "Exif.Photo.FocalLength");
  const auto width = image->pixelWidth();
  if (focal_mm) {
    const auto res = number(exif, "Exif.Photo.FocalPlaneXResolution");
    const auto unit_it = exif.findKey(Exiv2::ExifKey("Exif.Photo.FocalPlaneResolutionUnit"));
    // Resolution unit: 2 inch (the default), 3 cm, 4 mm.
    const long unit = unit_it != exif.end() && unit_it->count() > 0 ? unit_it->toLong(0) : 2;
    const double mm_per_unit = unit == 3 ? 10.0 : unit == 4 ? 1.0 : 25.4;
    if (res) {
      info.focal_px = *focal_mm * *res / mm_per_unit;
    } else if (const auto f35 = number(exif, "Exif.Photo.FocalLengthIn35mmFilm"); f35 && width > 0) {
      info.focal_px = *f35 / 36.0 * width;  // 36 mm: the long side of the 35 mm frame
    }
  }
  return info;
}

void writeExifGps(const std::string& path, double latitude, double longitude, double altitude, double focal_mm,
                  double focal_plane_x_resolution_px_per_mm) {
  try {
    auto image = Exiv2::ImageFactory::open(path);
    image->readMetadata();
    Exiv2::ExifData& exif = image->exifData();
    auto toDms = [](double deg) {
      deg = std::abs(deg);
      const int d = static_cast<int>(deg);
      const int m = static_cast<int>((deg - d) * 60.0);
      const double s = ((deg - d) * 60.0 - m) * 60.0;
      return std::to_string(d) + "/1 " + std::to_string(m) + "/1 " + std::to_string(std::llround(s * 1e6)) + "/1000000";
    };
    exif["Exif.GPSInfo.GPSLatitudeRef"] = latitude < 0 ? "S" : "N";
    exif["Exif.GPSInfo.GPSLatitude"] = toDms(latitude);
    exif["Exif.GPSInfo.GPSLongitudeRef"] = longitude < 0 ? "W" : "E";
    exif["Exif.GPSInfo.GPSLongitude"] = toDms(longitude);
    exif["Exif.GPSInfo.GPSAltitudeRef"] = Exiv2::byte(altitude < 0 ? 1 : 0);
    exif["Exif.GPSInfo.GPSAltitude"] = Exiv2::URational(static_cast<std::uint32_t>(std::llround(std::abs(altitude) * 1000)), 1000);
    exif["Exif.Photo.FocalLength"] = Exiv2::URational(static_cast<std::uint32_t>(std::llround(focal_mm * 1000)), 1000);
    exif["Exif.Photo.FocalPlaneXResolution"] =
        Exiv2::URational(static_cast<std::uint32_t>(std::llround(focal_plane_x_resolution_px_per_mm * 1000)), 1000);
    exif["Exif.Photo.FocalPlaneResolutionUnit"] = std::uint16_t(4);
    image->writeMetadata();
  } catch (const Exiv2::AnyError& e) {
    throw FileError(path, "EXIF", std::string("cannot write the metadata: ") + e.what());
  }
}

LocalTangentFrame::LocalTangentFrame(double latitude_deg, double longitude_deg, double height_m)
    : origin_geodetic_(latitude_deg, longitude_deg, height_m),
      origin_ecef_(geodeticToEcef(latitude_deg, longitude_deg, height_m)) {
  const double lat = latitude_deg * M_PI / 180.0, lon = longitude_deg * M_PI / 180.0;
  ecef_to_enu_ << -std::sin(lon), std::cos(lon), 0.0,                                          //
      -std::sin(lat) * std::cos(lon), -std::sin(lat) * std::sin(lon), std::cos(lat),           //
      std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat);
}

Eigen::Vector3d LocalTangentFrame::toLocal(double latitude_deg, double longitude_deg, double height_m) const {
  return ecef_to_enu_ * (geodeticToEcef(latitude_deg, longitude_deg, height_m) - origin_ecef_);
}

Eigen::Vector3d LocalTangentFrame::toGeodetic(const Eigen::Vector3d& enu) const {
  const Eigen::Vector3d ecef = origin_ecef_ + ecef_to_enu_.transpose() * enu;
  const double lon = std::atan2(ecef.y(), ecef.x());
  const double p = std::hypot(ecef.x(), ecef.y());
  double lat = std::atan2(ecef.z(), p * (1.0 - kE2)), h = 0.0;
  for (int i = 0; i < 10; ++i) {  // Bowring-style fixed point: converges to sub-mm in a few steps
    const double n = kA / std::sqrt(1.0 - kE2 * std::sin(lat) * std::sin(lat));
    h = p / std::cos(lat) - n;
    lat = std::atan2(ecef.z(), p * (1.0 - kE2 * n / (n + h)));
  }
  return {lat * 180.0 / M_PI, lon * 180.0 / M_PI, h};
}

}  // namespace volchange::registration
