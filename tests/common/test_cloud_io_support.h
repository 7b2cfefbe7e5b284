#pragma once
// Generated clouds with known coordinates and fields, for the format round-trip tests (tests/common and
// tests/cli).

#include <volchange/common/point_cloud.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <random>

namespace volchange::test {

/// \p n points of a 300 x 300 x 60 m site. With \p utm the shift puts them at UTM-sized coordinates
/// (x ~ 5.1e5, y ~ 5.4e6), else around the origin. Fields: intensity (uint16), classification (uint8),
/// gps_time (float64, non-integer seconds), scalar_distance (float32, signed).
inline PointCloud makeSurveyCloud(std::size_t n, bool utm, unsigned seed = 7) {
  PointCloud c;
  if (utm) c.shift = Eigen::Vector3d(512300.0, 5412300.0, 200.0);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> xy(-150.0f, 150.0f), z(-20.0f, 40.0f), d(-2.5f, 2.5f);
  c.points.reserve(n);
  for (std::size_t i = 0; i < n; ++i) c.points.emplace_back(xy(rng), xy(rng), z(rng));
  ScalarField& intensity = c.addField("intensity", FieldType::UInt16);
  for (std::size_t i = 0; i < n; ++i) intensity.values[i] = static_cast<double>(rng() % 65536);
  ScalarField& cls = c.addField("classification", FieldType::UInt8);
  for (std::size_t i = 0; i < n; ++i) cls.values[i] = static_cast<double>(rng() % 20);
  ScalarField& t = c.addField("gps_time", FieldType::Float64);
  for (std::size_t i = 0; i < n; ++i) t.values[i] = 300000.0 + static_cast<double>(i) * 1.0e-5 + 1.0 / 3.0;
  ScalarField& dist = c.addField("scalar_distance", FieldType::Float32);
  for (std::size_t i = 0; i < n; ++i) dist.values[i] = static_cast<double>(d(rng));
  return c;
}

/// The largest distance between point i of \p a and of \p b, in global coordinates (metres).
inline double maxGlobalError(const PointCloud& a, const PointCloud& b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i)
    worst = std::max(worst, (a.global(i) - b.global(i)).cwiseAbs().maxCoeff());
  return worst;
}

/// Best wall-clock time of \p runs calls of \p f, in seconds: the least disturbed by other work on the machine.
inline double bestSeconds(int runs, const std::function<void()>& f) {
  double best = 1e30;
  for (int r = 0; r < runs; ++r) {
    const auto start = std::chrono::steady_clock::now();
    f();
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  return best;
}

}  // namespace volchange::test
