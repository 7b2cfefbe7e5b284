#pragma once
/// \file
/// The plugin side of the ABI for plugins written in C++: an action is a function of an ActionContext
/// (input clouds, parameters, progress, log) filling an ActionResult; runAction() keeps every exception
/// on the plugin's side of the boundary and releaseResult() frees what it allocated.
///
/// \code
///   vc_status runSmooth(const vc_run_args* args, vc_result* result) {
///     return volchange::plugins::sdk::runAction(args, result, [](const auto& in, auto& out) {
///       volchange::PointCloud cloud = in.input(0);
///       ... the library call, with in.number("radius") and in.progress() ...
///       out.addCloud("smoothed", std::move(cloud));
///     });
///   }
///   const vc_plugin plugin{VOLCHANGE_PLUGIN_ABI_VERSION, "smooth", "...", "1.0", actions, 1,
///                          volchange::plugins::sdk::releaseResult};
/// \endcode

#include <volchange/common/point_cloud.h>
#include <volchange/common/progress.h>
#include <volchange/plugins/plugin_abi.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace volchange::plugins::sdk {

class ActionContext {
 public:
  explicit ActionContext(const vc_run_args& args);
  std::size_t inputCount() const { return inputs_.size(); }
  /// Input cloud \p i (a copy owned by the context, in the host's shift).
  const PointCloud& input(std::size_t i) const;
  /// The parameter's text; throws volchange::Error when the host did not pass it.
  const std::string& param(const std::string& name) const;
  long long integer(const std::string& name) const;
  double number(const std::string& name) const;
  bool flag(const std::string& name) const;
  /// The host's progress callback as a volchange::ProgressCallback (false = the host asked to stop).
  ProgressCallback progress() const;
  void log(vc_log_level level, const std::string& message) const;

 private:
  const vc_run_args& args_;
  std::vector<PointCloud> inputs_;
  std::vector<std::pair<std::string, std::string>> params_;
};

struct ResultStorage;

class ActionResult {
 public:
  explicit ActionResult(ResultStorage& storage) : storage_(storage) {}
  /// Outputs are added in the order their ports are declared.
  void addCloud(const std::string& port, PointCloud cloud);
  void addValue(const std::string& name, double value);
  void setReport(const std::string& report);

 private:
  ResultStorage& storage_;
};

using ActionBody = std::function<void(const ActionContext&, ActionResult&)>;

/// Runs \p body and fills \p result. volchange::Cancelled gives VC_CANCELLED; any other exception gives
/// VC_ERROR with its message. Never throws.
vc_status runAction(const vc_run_args* args, vc_result* result, const ActionBody& body) noexcept;

/// The vc_plugin::release_result of every plugin built with this SDK.
void releaseResult(vc_result* result);

}  // namespace volchange::plugins::sdk
