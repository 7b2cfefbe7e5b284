#include "cloud_builder.h"

#include <volchange/common/error.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace volchange {

namespace {
// Beyond 2^13 m from the shift, a float's spacing exceeds 1 mm (2^13 * 2^-23 = 2^-10 m).
constexpr float kMillimetreFloatLimit = 8192.0f;
}  // namespace

CloudBuilder::CloudBuilder(PointCloud& cloud, const std::string& path, const ReadOptions& options,
                           const char* record, std::size_t expected)
    : cloud_(cloud), path_(path), options_(options), record_(record) {
  cloud_.points.reserve(expected);
}

bool CloudBuilder::add(const Eigen::Vector3d& p, std::uint64_t number) {
  if (!p.allFinite()) {
    if (!options_.skip_invalid_points)
      throw FileError(path_, std::string(record_) + " " + std::to_string(number),
                      "NaN or infinite coordinate (allow skipping invalid points to read the rest)");
    if (skipped_++ == 0) first_skipped_ = number;
    return false;
  }
  if (!shift_chosen_) {
    cloud_.shift = options_.shift.shiftFor(p);
    shift_chosen_ = true;
    if (options_.on_shift_chosen) options_.on_shift_chosen(cloud_.shift);
  }
  const Eigen::Vector3f local = (p - cloud_.shift).cast<float>();
  max_abs_local_ = std::max(max_abs_local_, local.cwiseAbs().maxCoeff());
  cloud_.points.push_back(local);
  return true;
}

void CloudBuilder::finish() {
  if (skipped_ > 0) {
    std::ostringstream s;
    s << "skipped " << skipped_ << " point" << (skipped_ == 1 ? "" : "s")
      << " with a NaN or infinite coordinate (the first: " << record_ << " " << first_skipped_ << ")";
    cloud_.source.warnings.push_back(s.str());
  }
  if (max_abs_local_ > kMillimetreFloatLimit) {
    std::ostringstream s;
    s << "coordinates reach " << max_abs_local_
      << " m from the shift origin, where float spacing exceeds 1 mm: use an automatic or explicit shift";
    cloud_.source.warnings.push_back(s.str());
  }
}

}  // namespace volchange
