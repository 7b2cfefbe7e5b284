#include <volchange/plugins/plugin_search.h>

#include <volchange/common/error.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <set>

namespace fs = std::filesystem;

namespace volchange::plugins {

std::vector<std::string> pluginSearchPath() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("VOLCHANGE_PLUGIN_PATH")) {
    std::string list = env;
    std::size_t start = 0;
    while (start <= list.size()) {
      const std::size_t end = std::min(list.find(':', start), list.size());
      if (end > start) dirs.push_back(list.substr(start, end - start));
      start = end + 1;
    }
  }
  // A relocated install (or the build tree, which has the same layout) finds its own plugins first.
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) dirs.push_back((exe.parent_path().parent_path() / VOLCHANGE_PLUGIN_SUBDIR).lexically_normal().string());
  dirs.push_back(VOLCHANGE_PLUGIN_INSTALL_DIR);

  std::vector<std::string> unique;
  std::set<std::string> seen;
  for (auto& d : dirs)
    if (seen.insert(d).second) unique.push_back(std::move(d));
  return unique;
}

Discovery discoverPlugins(const std::vector<std::string>& directories) {
  Discovery found;
  std::set<std::string> names, paths;
  for (const auto& dir : directories) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    std::vector<fs::path> libraries;
    for (const auto& entry : fs::directory_iterator(dir, ec))
      if (entry.path().extension() == ".so" && entry.is_regular_file(ec)) libraries.push_back(entry.path());
    std::sort(libraries.begin(), libraries.end());
    for (const auto& lib : libraries) {
      const std::string canonical = fs::weakly_canonical(lib, ec).string();
      if (!paths.insert(canonical).second) continue;
      try {
        auto plugin = Plugin::load(lib.string());
        if (names.insert(plugin->info().name).second) found.plugins.push_back(std::move(plugin));
      } catch (const Error& e) {
        found.errors.push_back(e.what());
      }
    }
  }
  return found;
}

std::shared_ptr<Plugin> findPlugin(const std::string& name_or_path, const std::vector<std::string>& directories) {
  const bool is_path = name_or_path.find('/') != std::string::npos ||
                       (name_or_path.size() > 3 && name_or_path.compare(name_or_path.size() - 3, 3, ".so") == 0);
  if (is_path) return Plugin::load(name_or_path);
  Discovery found = discoverPlugins(directories);
  std::string known;
  for (auto& p : found.plugins) {
    if (p->info().name == name_or_path) return p;
    known += (known.empty() ? "" : ", ") + p->info().name;
  }
  std::string searched;
  for (const auto& d : directories) searched += (searched.empty() ? "" : ":") + d;
  throw Error("no plugin named '" + name_or_path + "' in " + searched + " (found: " +
              (known.empty() ? std::string("none") : known) + "; set VOLCHANGE_PLUGIN_PATH)");
}

}  // namespace volchange::plugins
