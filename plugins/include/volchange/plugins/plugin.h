#pragma once
/// \file
/// The host side of the plugin ABI: load one plugin library, read what it declares, run its actions.
///
/// \code
///   auto plugin = volchange::plugins::Plugin::load("lib/volchange/plugins/volchange_detect.so");
///   volchange::plugins::RunOptions options;
///   options.params["depth"] = "10";
///   auto out = plugin->run("detect", {&reference, &target}, options);
///   const volchange::PointCloud& ref = out.cloud("reference");   // with `changed`, `change_score`
/// \endcode

#include <volchange/common/point_cloud.h>
#include <volchange/common/progress.h>
#include <volchange/plugins/plugin_abi.h>

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace volchange::plugins {

struct ParamInfo {
  std::string name;
  vc_param_type type = VC_PARAM_DOUBLE;
  std::string default_value;
  bool has_range = false;  ///< min/max apply
  double min = 0.0, max = 0.0;
  std::string help;
};

struct PortInfo {
  std::string name;
  std::string help;
  std::vector<std::string> fields;
};

struct ActionInfo {
  std::string name;
  std::string description;
  std::vector<ParamInfo> params;
  std::vector<PortInfo> inputs;
  std::vector<PortInfo> outputs;
  const ParamInfo* param(const std::string& name) const;
};

struct PluginInfo {
  std::string path;
  std::string name;
  std::string description;
  std::string version;
  std::uint32_t abi_version = 0;
  std::vector<ActionInfo> actions;
  const ActionInfo* action(const std::string& name) const;
};

/// "int", "double", "bool", "string".
const char* paramTypeName(vc_param_type type);
/// "info", "warning", "error".
const char* logLevelName(vc_log_level level);

struct RunOptions {
  /// Parameters by name, as text; the ones not given take the declared default.
  std::map<std::string, std::string> params;
  /// Returning false cancels the run: Plugin::run then throws volchange::Cancelled.
  ProgressCallback progress;
  std::function<void(vc_log_level, const std::string&)> log;
};

struct RunOutput {
  std::vector<std::pair<std::string, PointCloud>> clouds;  ///< one per output port, in declared order
  std::vector<std::pair<std::string, double>> values;
  std::string report;
  /// The cloud of output port \p port; throws volchange::Error when there is none.
  const PointCloud& cloud(const std::string& port) const;
  /// The value called \p name; throws volchange::Error when there is none.
  double value(const std::string& name) const;
};

/// A loaded plugin library. The library stays loaded while a Plugin (or a shared_ptr to it) lives.
class Plugin {
 public:
  /// dlopen()s \p path, finds VOLCHANGE_PLUGIN_ENTRY_NAME and checks the ABI version and the descriptor.
  /// Throws volchange::FileError naming the path and what is wrong (cannot be loaded, missing symbol,
  /// wrong ABI version, malformed descriptor).
  static std::shared_ptr<Plugin> load(const std::string& path);
  ~Plugin();
  Plugin(const Plugin&) = delete;
  Plugin& operator=(const Plugin&) = delete;

  const PluginInfo& info() const { return info_; }

  /// Checks \p inputs and \p options against what \p action declares (input count, unknown parameters,
  /// types, ranges), runs it, and copies its outputs out of the plugin. Throws volchange::Error with the
  /// plugin's own message when the action fails, volchange::Cancelled when the progress callback said stop.
  RunOutput run(const std::string& action, const std::vector<const PointCloud*>& inputs,
                const RunOptions& options = {}) const;

 private:
  Plugin(void* handle, const vc_plugin* descriptor, PluginInfo info);
  void* handle_;
  const vc_plugin* descriptor_;
  PluginInfo info_;
};

}  // namespace volchange::plugins
