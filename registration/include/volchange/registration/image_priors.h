#pragma once
/// \file
/// What is known of each image before registration: its GPS position (from a priors CSV or the image's
/// EXIF) and the focal length in pixels (EXIF focal length and sensor size).
///
/// \code
///   auto priors = volchange::registration::readPriorsCsv("date2/priors.csv");   // image,x,y,z[,sigma_m]
///   volchange::registration::ExifInfo exif = readExif("IMG_0001.JPG");
///   if (exif.has_gps) { LocalTangentFrame frame(exif.latitude, exif.longitude, exif.altitude);  ... }
/// \endcode

#include <Eigen/Core>

#include <map>
#include <optional>
#include <string>

namespace volchange::registration {

/// A camera centre measured by GPS, in metres of a projected or local frame.
struct PositionPrior {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double sigma_m = 0.0;  ///< one-sigma accuracy per axis
  bool valid = false;
};

/// Reads `image,x,y,z[,sigma_m]` (header line required). Images are keyed by file name as written.
/// \p default_sigma_m is used on rows without a sigma. Throws FileError naming the line on bad input.
std::map<std::string, PositionPrior> readPriorsCsv(const std::string& path, double default_sigma_m);

/// The EXIF tags registration uses.
struct ExifInfo {
  bool has_gps = false;
  double latitude = 0.0;   ///< degrees, north positive
  double longitude = 0.0;  ///< degrees, east positive
  double altitude = 0.0;   ///< metres above the ellipsoid or sea level, as the camera wrote it
  /// Focal length in pixels of the original image from FocalLength and the sensor size
  /// (FocalPlaneXResolution, or the 35 mm equivalent); unset when the tags are missing.
  std::optional<double> focal_px;
};

/// Reads the EXIF of \p path; a file without EXIF gives an empty ExifInfo. Throws FileError when the
/// file cannot be opened.
ExifInfo readExif(const std::string& path);

/// Writes GPS and focal-length tags into an existing JPEG (used to make test data as a camera would).
void writeExifGps(const std::string& path, double latitude, double longitude, double altitude,
                  double focal_mm, double focal_plane_x_resolution_px_per_mm);

/// East-North-Up metres about a geodetic origin on WGS84: exact (through ECEF), valid at any range.
class LocalTangentFrame {
 public:
  LocalTangentFrame(double latitude_deg, double longitude_deg, double height_m);
  Eigen::Vector3d toLocal(double latitude_deg, double longitude_deg, double height_m) const;
  Eigen::Vector3d toGeodetic(const Eigen::Vector3d& enu) const;  ///< latitude, longitude, height
  Eigen::Vector3d origin() const { return origin_geodetic_; }

 private:
  Eigen::Vector3d origin_geodetic_;
  Eigen::Vector3d origin_ecef_;
  Eigen::Matrix3d ecef_to_enu_;
};

}  // namespace volchange::registration
