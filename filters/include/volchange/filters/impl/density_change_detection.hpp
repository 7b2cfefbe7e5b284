#pragma once

#include <volchange/common/error.h>
#include <volchange/filters/density_change_detection.h>

#include <cmath>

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
  const PointCloud& input = *this->input_;
  scores_.assign(input.size(), 0.0f);
  changed_.assign(input.size(), 0);
  reference_changed_.clear();
  voxels_.clear();
  if (!reference_) throw Error("DensityChangeDetection: no reference cloud: call setReferenceCloud() before filter()");

  const auto finite = [](const PointT& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); };
  volchange::PointCloud target, reference;
  std::vector<pcl::index_t> target_source;  // target point -> input index
  target.points.reserve(this->indices_->size());
  target_source.reserve(this->indices_->size());
  for (const pcl::index_t i : *this->indices_) {
    const PointT& p = input[static_cast<std::size_t>(i)];
    if (!finite(p)) continue;
    target.points.emplace_back(p.x, p.y, p.z);
    target_source.push_back(i);
  }
  std::vector<std::size_t> reference_source;
  reference.points.reserve(reference_->size());
  for (std::size_t i = 0; i < reference_->size(); ++i) {
    const PointT& p = (*reference_)[i];
    if (!finite(p)) continue;
    reference.points.emplace_back(p.x, p.y, p.z);
    reference_source.push_back(i);
  }
  reference_changed_.assign(reference_->size(), 0);

  if (!target.empty() && !reference.empty()) {
    HierarchicalOctreeComparator comparator;
    comparator.setOptions(options_);
    comparator.setReferenceCloud(reference);
    comparator.setTargetCloud(target);
    summary_ = comparator.compute();
    voxels_ = comparator.finestChangedVoxels();
    for (std::size_t k = 0; k < target_source.size(); ++k) {
      changed_[static_cast<std::size_t>(target_source[k])] = comparator.targetChanged()[k];
      scores_[static_cast<std::size_t>(target_source[k])] = comparator.targetScores()[k];
    }
    for (std::size_t k = 0; k < reference_source.size(); ++k)
      reference_changed_[reference_source[k]] = comparator.referenceChanged()[k];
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
