#pragma once
// What every reader does with the points it decodes: choose the shift from the first valid point,
// store float coordinates relative to it, skip (or refuse) NaN/infinite points, and say so in the
// cloud's warnings. Private to volchange_common.

#include <volchange/common/cloud_io.h>

#include <cstdint>
#include <string>

namespace volchange {

class CloudBuilder {
 public:
  /// \p record names one record in messages ("vertex", "line", "point"). \p expected reserves memory:
  /// callers pass a count they have already checked against the file's size.
  CloudBuilder(PointCloud& cloud, const std::string& path, const ReadOptions& options, const char* record,
               std::size_t expected);

  /// Adds the point \p p, given in the file's coordinates; \p number identifies it in messages.
  /// Returns false when it was skipped for a NaN or infinite coordinate; throws FileError instead
  /// when the options do not allow skipping.
  bool add(const Eigen::Vector3d& p, std::uint64_t number);

  /// Records the warnings (points skipped, float precision lost) in cloud.source.warnings.
  void finish();

 private:
  PointCloud& cloud_;
  const std::string& path_;
  const ReadOptions& options_;
  const char* record_;
  bool shift_chosen_ = false;
  std::uint64_t skipped_ = 0;
  std::uint64_t first_skipped_ = 0;
  float max_abs_local_ = 0.0f;
};

}  // namespace volchange
