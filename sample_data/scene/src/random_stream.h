#pragma once
// The scene's random numbers: xoshiro256** with its own uniform and normal draws, because
// std::normal_distribution (and friends) are implementation-defined and a seed must give the same clouds
// with every compiler and standard library.

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <initializer_list>

namespace volchange::scene::detail {

/// Streams are keyed by (seed, purpose, date, item): each surface piece, hole set, outlier set and tree
/// of each date draws from its own stream, so switching one artefact off does not shift the draws of the
/// others (a cloud without holes is a superset of the same cloud with holes).
class RandomStream {
 public:
  RandomStream(std::uint64_t seed, std::initializer_list<std::uint64_t> key) {
    std::uint64_t x = seed ^ 0x5ca1ab1e0ddba11ULL;
    for (const std::uint64_t k : key) {
      x = splitmix(x) ^ (k * 0x9e3779b97f4a7c15ULL + 0x632be59bd9b4e019ULL);
    }
    for (auto& s : s_) s = splitmix(x);
  }

  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

  /// Standard normal (Box-Muller, both values of a pair used).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = uniform();
    while (u1 <= 0.0) u1 = uniform();
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * M_PI * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * M_PI * u2);
  }

  Eigen::Vector3d unitVector() {
    const double z = uniform(-1.0, 1.0);
    const double a = uniform(0.0, 2.0 * M_PI);
    const double r = std::sqrt(1.0 - z * z);
    return {r * std::cos(a), r * std::sin(a), z};
  }

  /// floor(expected) or one more, with the probability of the fraction: the mean is \p expected.
  std::size_t count(double expected) {
    const double base = std::floor(expected);
    return static_cast<std::size_t>(base) + (uniform() < expected - base ? 1 : 0);
  }

 private:
  static std::uint64_t splitmix(std::uint64_t& x) {
    std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

  std::uint64_t s_[4];
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace volchange::scene::detail
