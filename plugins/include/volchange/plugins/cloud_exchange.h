#pragma once
/// \file
/// volchange::PointCloud to and from the ABI's vc_cloud, shared by the host and the plugin side.

#include <volchange/common/point_cloud.h>
#include <volchange/plugins/plugin_abi.h>

#include <string>
#include <vector>

namespace volchange::plugins {

/// A vc_cloud that points into a PointCloud's own storage (no copy). Valid while the PointCloud lives and
/// is not resized; the vc_cloud is writable only because the ABI's struct is: inputs are read-only.
class CloudView {
 public:
  CloudView(const PointCloud& cloud, std::string port_name);
  CloudView(const CloudView&) = delete;
  CloudView& operator=(const CloudView&) = delete;
  CloudView(CloudView&&) = default;
  const vc_cloud& get() const { return view_; }

 private:
  std::string name_;
  std::vector<vc_scalar_field> fields_;
  vc_cloud view_{};
};

/// A deep copy of \p cloud into a PointCloud, checking what a foreign plugin or host could get wrong
/// (null arrays, unnamed or duplicate fields). Throws volchange::Error naming \p what.
PointCloud toPointCloud(const vc_cloud& cloud, const std::string& what);

}  // namespace volchange::plugins
