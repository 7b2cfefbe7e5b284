#pragma once
/// \file
/// Approximate nearest neighbours among one image's descriptors: randomised kd-trees (FLANN, from OpenCV),
/// built once per image and searched by every pair the image is in. Against the exhaustive search this
/// trades a few percent of the matches (mostly ambiguous ones the ratio test would drop) for a cost that
/// grows as n log n instead of n^2 with the features per image.
///
/// \code
///   volchange::registration::DescriptorIndex index_b(b, 4);
///   std::vector<NearestTwo> nn = index_b.nearestTwo(a, 128);   // for each feature of a
/// \endcode

#include <volchange/registration/image_features.h>

#include <memory>
#include <vector>

namespace volchange::registration {

/// A descriptor's nearest and second-nearest neighbours among another image's, by squared L2 distance.
struct NearestTwo {
  int index = -1;  ///< the nearest; -1 when none was found
  float best_sq = 0.0f;
  float second_sq = 0.0f;
};

class DescriptorIndex {
 public:
  /// Indexes \p features' descriptors, which must outlive the index (they are not copied). The trees are
  /// randomised from a fixed seed, so the same features give the same index on any thread.
  DescriptorIndex(const ImageFeatures& features, int trees);
  ~DescriptorIndex();
  DescriptorIndex(DescriptorIndex&&) noexcept;
  DescriptorIndex& operator=(DescriptorIndex&&) noexcept;

  /// For each descriptor of \p queries, its two nearest here, visiting up to \p checks leaves.
  std::vector<NearestTwo> nearestTwo(const ImageFeatures& queries, int checks) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace volchange::registration
