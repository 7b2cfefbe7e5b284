#pragma once
/// \file
/// Finding plugins: the directories of VOLCHANGE_PLUGIN_PATH (colon-separated), then the install
/// directory (lib/volchange/plugins beside the running program's bin/, then the configured prefix).

#include <volchange/plugins/plugin.h>

#include <memory>
#include <string>
#include <vector>

namespace volchange::plugins {

/// The directories searched, in order, without duplicates; missing directories are kept (and skipped).
std::vector<std::string> pluginSearchPath();

struct Discovery {
  std::vector<std::shared_ptr<Plugin>> plugins;  ///< first of each name wins, search-path order
  std::vector<std::string> errors;               ///< one sentence per library that failed to load
};

/// Loads every *.so in \p directories (sorted by file name within each directory). A library that fails
/// is reported in errors and does not stop the others.
Discovery discoverPlugins(const std::vector<std::string>& directories = pluginSearchPath());

/// \p name_or_path is a plugin's declared name or a path to a library (it contains a '/' or ends in .so).
/// Throws volchange::Error listing the names found when no plugin has that name.
std::shared_ptr<Plugin> findPlugin(const std::string& name_or_path,
                                   const std::vector<std::string>& directories = pluginSearchPath());

}  // namespace volchange::plugins
