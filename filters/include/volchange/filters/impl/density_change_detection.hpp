#pragma once

#include <volchange/common/error.h>
#include <volchange/filters/density_change_detection.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace volchange {

template <typename PointT>
void DensityChangeDetection<PointT>::setOptions(const HierarchicalOctreeComparator::Options& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error("DensityChangeDetection: " + why);
  options_ = options;
}

template <typename PointT>
void DensityChangeDetection<PointT>::applyFilter(pcl::Indices& indices) {
  indices.clear();
  this->removed_indices_->clear();
  removed_reference_.clear();
  revealed_ = 0;
  const PointCloud& input = *this->input_;
  scores_.assign(input.size(), 0.0f);
  changed_.assign(input.size(), 0);
  reference_changed_.clear();
  voxels_.clear();
  summary_ = HierarchicalOctreeComparator::Summary();
  if (!reference_) throw Error("DensityChangeDetection: no reference cloud: call setReferenceCloud() before filter()");
  reference_changed_.assign(reference_->size(), 0);

  const auto finite = [](const PointT& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); };
  // The indexed finite points, and where each came from.
  const auto gather = [&](const PointCloud& cloud, const pcl::Indices* subset, volchange::PointCloud& out,
                          std::vector<pcl::index_t>& source) {
    const std::size_t n = subset ? subset->size() : cloud.size();
    out.points.reserve(n);
    source.reserve(n);
    for (std::size_t k = 0; k < n; ++k) {
      const pcl::index_t i = subset ? (*subset)[k] : static_cast<pcl::index_t>(k);
      if (i < 0 || static_cast<std::size_t>(i) >= cloud.size())
        throw Error("DensityChangeDetection: index " + std::to_string(i) + " outside a cloud of " +
                    std::to_string(cloud.size()) + " points");
      const PointT& p = cloud[static_cast<std::size_t>(i)];
      if (!finite(p)) continue;
      out.points.emplace_back(p.x, p.y, p.z);
      source.push_back(i);
    }
  };
  volchange::PointCloud target, reference;
  std::vector<pcl::index_t> target_source, reference_source;
  gather(input, this->indices_.get(), target, target_source);
  gather(*reference_, reference_indices_.get(), reference, reference_source);

  if (!target.empty() && !reference.empty()) {
    density_change_detail::Verdicts v = density_change_detail::compare(reference, target, options_);
    summary_ = std::move(v.summary);
    voxels_ = std::move(v.voxels);
    revealed_ = v.target_revealed;
    for (std::size_t k = 0; k < target_source.size(); ++k) {
      changed_[static_cast<std::size_t>(target_source[k])] = v.target_changed[k];
      scores_[static_cast<std::size_t>(target_source[k])] = v.target_scores[k];
    }
    for (std::size_t k = 0; k < reference_source.size(); ++k)
      if (v.reference_changed[k]) {
        reference_changed_[static_cast<std::size_t>(reference_source[k])] = 1;
        removed_reference_.push_back(reference_source[k]);
      }
    std::sort(removed_reference_.begin(), removed_reference_.end());
  }

  for (const pcl::index_t i : *this->indices_) {
    const std::size_t u = static_cast<std::size_t>(i);
    const bool keep = finite(input[u]) && (changed_[u] != 0) != this->negative_;
    if (keep) indices.push_back(i);
    else if (this->extract_removed_indices_) this->removed_indices_->push_back(i);
  }
}

}  // namespace volchange

#define PCL_INSTANTIATE_DensityChangeDetection(T) template class volchange::DensityChangeDetection<T>;
