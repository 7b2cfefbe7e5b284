#include "synthetic_site.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <iostream>

namespace volchange::test {

void SurfaceSampler::rectangle(LabelledCloud& out, const Eigen::Vector3d& corner, const Eigen::Vector3d& u,
                               const Eigen::Vector3d& v, std::uint8_t l, const Mask& skip) {
  const double area = u.cross(v).norm();
  const Eigen::Vector3d normal = u.cross(v).normalized();
  const auto n = static_cast<long>(std::lround(area / (spacing_ * spacing_)));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, noise_);
  for (long i = 0; i < n; ++i) {
    const Eigen::Vector3d p = corner + unit(rng_) * u + unit(rng_) * v + noise(rng_) * normal;
    if (skip && skip(p)) continue;
    out.append(p, l);
  }
}

void SurfaceSampler::box(LabelledCloud& out, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, std::uint8_t l,
                         const Mask& skip) {
  const Eigen::Vector3d d = hi - lo;
  const Eigen::Vector3d ex(d.x(), 0, 0), ey(0, d.y(), 0), ez(0, 0, d.z());
  rectangle(out, {lo.x(), lo.y(), hi.z()}, ex, ey, l, skip);  // roof
  sides(out, lo, hi, l, skip);
}

void SurfaceSampler::sides(LabelledCloud& out, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, std::uint8_t l,
                           const Mask& skip) {
  const Eigen::Vector3d d = hi - lo;
  const Eigen::Vector3d ex(d.x(), 0, 0), ey(0, d.y(), 0), ez(0, 0, d.z());
  rectangle(out, lo, ex, ez, l, skip);                        // south
  rectangle(out, {lo.x(), hi.y(), lo.z()}, ex, ez, l, skip);  // north
  rectangle(out, lo, ey, ez, l, skip);                        // west
  rectangle(out, {hi.x(), lo.y(), lo.z()}, ey, ez, l, skip);  // east
}

void SurfaceSampler::ball(LabelledCloud& out, const Eigen::Vector3d& center, double radius, int n, std::uint8_t l) {
  std::uniform_real_distribution<double> cube(-1.0, 1.0);
  for (int i = 0; i < n;) {
    const Eigen::Vector3d q(cube(rng_), cube(rng_), cube(rng_));
    if (q.squaredNorm() > 1.0) continue;
    out.append(center + radius * q, l);
    ++i;
  }
}

void addSite(SurfaceSampler& sampler, LabelledCloud& out, const Mask& skip) {
  const Eigen::Vector3d b_lo(5, 5, 0), b_hi(15, 15, 8);
  const auto ground_skip = [&](const Eigen::Vector3d& p) {
    const bool under_building = p.x() > b_lo.x() && p.x() < b_hi.x() && p.y() > b_lo.y() && p.y() < b_hi.y();
    return under_building || (skip && skip(p));
  };
  sampler.rectangle(out, {0, 0, 0}, {40, 0, 0}, {0, 40, 0}, 0, ground_skip);
  sampler.box(out, b_lo, b_hi, 0, skip);
}

double flaggedFraction(const std::vector<std::uint8_t>& flags, const std::vector<std::uint8_t>& label,
                       const std::function<bool(std::uint8_t)>& which) {
  std::size_t n = 0, f = 0;
  for (std::size_t i = 0; i < label.size(); ++i)
    if (which(label[i])) {
      ++n;
      f += flags[i] != 0;
    }
  return n == 0 ? 0.0 : static_cast<double>(f) / static_cast<double>(n);
}

double flaggedInBoth(const HierarchicalOctreeComparator& comparator, const LabelledCloud& reference,
                     const LabelledCloud& target, std::uint8_t which) {
  std::vector<std::uint8_t> flags = comparator.referenceChanged(), labels = reference.label;
  flags.insert(flags.end(), comparator.targetChanged().begin(), comparator.targetChanged().end());
  labels.insert(labels.end(), target.label.begin(), target.label.end());
  return flaggedFraction(flags, labels, [which](std::uint8_t l) { return l == which; });
}

HierarchicalOctreeComparator::Summary compare(HierarchicalOctreeComparator& comparator, const PointCloud& reference,
                                              const PointCloud& target,
                                              const HierarchicalOctreeComparator::Options& options) {
  comparator.setOptions(options);
  comparator.setReferenceCloud(reference);
  comparator.setTargetCloud(target);
  const auto summary = comparator.compute();
  std::cout << summary.FullReport();
  return summary;
}

void expectFlaggedShares(const HierarchicalOctreeComparator& comparator, const LabelledCloud& reference,
                         const LabelledCloud& target, std::initializer_list<FlaggedShare> bounds) {
  for (const FlaggedShare& b : bounds) {
    const double share = flaggedInBoth(comparator, reference, target, b.label);
    std::printf("%s %.4f\n", b.name, share);
    EXPECT_GE(share, b.at_least) << b.name;
    EXPECT_LE(share, b.at_most) << b.name;
  }
}

}  // namespace volchange::test
