#pragma once
/// \file
/// The project manifest of `volchange register`: a CSV with header `date,images,priors`, one survey date a
/// line, in acquisition order; paths relative to the manifest's folder; priors may be empty (GPS from EXIF).

#include <string>
#include <vector>

namespace volchange::registration {

struct ManifestDate {
  std::string name;
  std::string images_folder;
  std::string priors_csv;  ///< empty: GPS from the images' EXIF
};

/// Throws FileError naming the line on a bad header, a missing folder or a duplicate date.
std::vector<ManifestDate> readManifest(const std::string& path);

/// The image files of \p folder (jpg, jpeg, png, tif, tiff, any case), sorted by name. Throws FileError
/// when the folder is missing or holds none.
std::vector<std::string> listImages(const std::string& folder);

}  // namespace volchange::registration
