#pragma once
/// \file
/// Per-point accuracy of change flags against a truth: what the tests and benchmarks report.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace volchange {

struct ChangeAccuracy {
  std::size_t true_positives = 0, false_positives = 0, false_negatives = 0, true_negatives = 0;

  /// Adds one cloud's flags (1 = changed) against its truth; throws volchange::Error when sizes differ.
  void add(const std::vector<std::uint8_t>& flags, const std::vector<std::uint8_t>& truth);

  double precision() const;  ///< 1 when nothing was flagged
  double recall() const;     ///< 1 when nothing changed
  double f1() const;
  /// "precision 0.981 recall 0.962 F1 0.971 (tp .. fp .. fn ..)"
  std::string report() const;
};

}  // namespace volchange
