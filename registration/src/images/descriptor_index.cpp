#include <volchange/registration/descriptor_index.h>

#include <opencv2/flann.hpp>

namespace volchange::registration {

struct DescriptorIndex::Impl {
  cv::flann::Index index;
  int size = 0;
};

DescriptorIndex::DescriptorIndex(const ImageFeatures& features, int trees) : impl_(std::make_unique<Impl>()) {
  impl_->size = static_cast<int>(features.size());
  if (impl_->size < 2) return;
  const cv::Mat data(impl_->size, 128, CV_32F, const_cast<float*>(features.descriptors.data()));
  // FLANN draws its random split dimensions from cv::theRNG(), which is per thread: seeding it here (and
  // restoring the caller's state) makes the trees independent of the thread and of what ran before.
  const cv::RNG caller_state = cv::theRNG();
  cv::theRNG() = cv::RNG(0x5EEDu);
  impl_->index.build(data, cv::flann::KDTreeIndexParams(trees), cvflann::FLANN_DIST_L2);
  cv::theRNG() = caller_state;
}

DescriptorIndex::~DescriptorIndex() = default;
DescriptorIndex::DescriptorIndex(DescriptorIndex&&) noexcept = default;
DescriptorIndex& DescriptorIndex::operator=(DescriptorIndex&&) noexcept = default;

std::vector<NearestTwo> DescriptorIndex::nearestTwo(const ImageFeatures& queries, int checks) const {
  std::vector<NearestTwo> out(queries.size());
  if (impl_->size < 2 || queries.size() == 0) return out;
  const cv::Mat q(static_cast<int>(queries.size()), 128, CV_32F, const_cast<float*>(queries.descriptors.data()));
  cv::Mat indices(q.rows, 2, CV_32S), dists(q.rows, 2, CV_32F);
  impl_->index.knnSearch(q, indices, dists, 2, cv::flann::SearchParams(checks));
  for (int i = 0; i < q.rows; ++i) {
    const int first = indices.at<int>(i, 0), second = indices.at<int>(i, 1);
    if (first < 0 || second < 0) continue;
    out[i] = {first, dists.at<float>(i, 0), dists.at<float>(i, 1)};
  }
  return out;
}

}  // namespace volchange::registration
