#pragma once
/// \file
/// SIFT keypoints with RootSIFT descriptors, measured on an image downscaled to a maximum long side.
///
/// \code
///   volchange::registration::FeatureOptions opt;   // 2000 px long side, up to 8000 features
///   ImageFeatures f = extractFeatures("IMG_0001.JPG", opt);
/// \endcode

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace volchange::registration {

struct FeatureOptions {
  /// Long side of the working image. Larger finds more and more precise tie points; time and memory grow
  /// with its square. 0 keeps the original size.
  int max_image_size = 2000;
  /// Keeps the strongest features. Matching time grows with the square of this number.
  int max_features = 8000;
  /// SIFT's contrast threshold: lower finds more features on weak texture, with more noise among them.
  double contrast_threshold = 0.02;

  bool IsValid(std::string* error) const;
};

/// The features of one image. Positions are in working-image pixels (OpenCV's convention).
struct ImageFeatures {
  int width = 0;            ///< working image size
  int height = 0;
  int original_width = 0;   ///< the file's size
  int original_height = 0;
  std::vector<Eigen::Vector2f> keypoints;
  /// keypoints.size() x 128 RootSIFT descriptors, row after row (unit L2 norm each).
  std::vector<float> descriptors;
  /// Colour at each keypoint (R, G, B), for the exported tie points.
  std::vector<std::array<std::uint8_t, 3>> colors;

  std::size_t size() const { return keypoints.size(); }
  const float* descriptor(std::size_t i) const { return descriptors.data() + 128 * i; }
  double scaleToOriginal() const { return width > 0 ? static_cast<double>(original_width) / width : 1.0; }
};

/// Reads \p path and extracts its features. Throws FileError when the image cannot be read.
ImageFeatures extractFeatures(const std::string& path, const FeatureOptions& options);

/// Width times height of the image at \p path (from its header where it has one). Throws FileError when it
/// cannot be read.
double imagePixels(const std::string& path);

}  // namespace volchange::registration
