#include <volchange/filters/change_accuracy.h>

#include <volchange/common/error.h>

#include <cstdio>

namespace volchange {

void ChangeAccuracy::add(const std::vector<std::uint8_t>& flags, const std::vector<std::uint8_t>& truth) {
  if (flags.size() != truth.size())
    throw Error("ChangeAccuracy: " + std::to_string(flags.size()) + " flags for " + std::to_string(truth.size()) +
                " truth labels");
  for (std::size_t i = 0; i < flags.size(); ++i) {
    const bool f = flags[i] != 0, t = truth[i] != 0;
    (f ? (t ? true_positives : false_positives) : (t ? false_negatives : true_negatives))++;
  }
}

double ChangeAccuracy::precision() const {
  const std::size_t flagged = true_positives + false_positives;
  return flagged == 0 ? 1.0 : static_cast<double>(true_positives) / static_cast<double>(flagged);
}

double ChangeAccuracy::recall() const {
  const std::size_t changed = true_positives + false_negatives;
  return changed == 0 ? 1.0 : static_cast<double>(true_positives) / static_cast<double>(changed);
}

double ChangeAccuracy::f1() const {
  const double p = precision(), r = recall();
  return p + r == 0.0 ? 0.0 : 2.0 * p * r / (p + r);
}

std::string ChangeAccuracy::report() const {
  char buffer[200];
  std::snprintf(buffer, sizeof buffer, "precision %.4f recall %.4f F1 %.4f (tp %zu fp %zu fn %zu)", precision(), recall(),
                f1(), true_positives, false_positives, false_negatives);
  return buffer;
}

}  // namespace volchange
