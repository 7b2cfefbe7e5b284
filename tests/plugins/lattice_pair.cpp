#include "lattice_pair.h"

#include <volchange/common/cloud_io.h>

#include <cmath>
#include <cstdint>
#include <functional>

namespace volchange::test {

namespace {

constexpr double kStep = 8.0 / 64.0;  // sampling, m
const Eigen::Vector3d kOrigin(512000.0, 5403000.0, 100.0);

// Deterministic +-1/64 m surface noise from the sample's indices (no RNG state to share between dates).
double noise(std::int64_t i, std::int64_t j, std::int64_t k) {
  std::uint64_t h = static_cast<std::uint64_t>(i * 73856093 ^ j * 19349663 ^ k * 83492791);
  h ^= h >> 13;
  h *= 0x5bd1e995;
  h ^= h >> 15;
  return (static_cast<int>(h % 3) - 1) / 64.0;
}

struct Builder {
  std::vector<Eigen::Vector3d> points;  // global
  // A rectangle spanned from corner c along unit axes u and v (lengths a, b), noise along n.
  void rect(const Eigen::Vector3d& c, const Eigen::Vector3d& u, double a, const Eigen::Vector3d& v, double b,
            const std::function<bool(const Eigen::Vector3d&)>& keep = {}) {
    const Eigen::Vector3d n = u.cross(v);
    const auto nu = static_cast<std::int64_t>(std::llround(a / kStep)), nv = static_cast<std::int64_t>(std::llround(b / kStep));
    for (std::int64_t i = 0; i <= nu; ++i)
      for (std::int64_t j = 0; j <= nv; ++j) {
        const Eigen::Vector3d p = c + u * (i * kStep) + v * (j * kStep);
        if (keep && !keep(p)) continue;
        points.push_back(kOrigin + p + n * noise(i + std::llround(c.x() * 8), j + std::llround(c.y() * 8), std::llround(c.z() * 8)));
      }
  }
  // The visible faces of an axis-aligned box on the ground: top and four sides.
  void box(const Eigen::Vector3d& lo, const Eigen::Vector3d& size) {
    const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(), Z = Eigen::Vector3d::UnitZ();
    rect(lo + Z * size.z(), X, size.x(), Y, size.y());
    rect(lo, X, size.x(), Z, size.z());
    rect(lo + Y * size.y(), X, size.x(), Z, size.z());
    rect(lo, Y, size.y(), Z, size.z());
    rect(lo + X * size.x(), Y, size.y(), Z, size.z());
  }
  PointCloud cloud() const {
    PointCloud c;
    c.shift = kOrigin;
    for (const auto& p : points) c.points.push_back((p - kOrigin).cast<float>());
    return c;
  }
};

bool outside(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& size) {
  return p.x() < lo.x() || p.x() > lo.x() + size.x() || p.y() < lo.y() || p.y() > lo.y() + size.y();
}

}  // namespace

LatticePair makeLatticePair() {
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d block_lo(6, 6, 0), block(4, 4, 3), pile_lo(15, 14, 0), pile(3, 3, 1.5), far(300, 4, 0);
  Builder ref, tgt;
  ref.rect({0, 0, 0}, X, 24, Y, 24, [&](const Eigen::Vector3d& p) { return outside(p, block_lo, block); });
  ref.box(block_lo, block);
  ref.rect(far, X, 4, Y, 4);

  tgt.rect(far, X, 4, Y, 4);
  tgt.rect({0, 0, 0}, X, 24, Y, 24, [&](const Eigen::Vector3d& p) { return outside(p, pile_lo, pile); });
  tgt.box(pile_lo, pile);
  return {ref.cloud(), tgt.cloud()};
}

void writeLatticePair(const std::string& reference_path, const std::string& target_path) {
  const LatticePair pair = makeLatticePair();
  writeCloud(reference_path, pair.reference);
  writeCloud(target_path, pair.target);
}

}  // namespace volchange::test
