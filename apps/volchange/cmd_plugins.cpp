// volchange plugins list | run: the plugins the host finds, and one of their actions on cloud files.

#include "command_line.h"

#include <volchange/common/atomic_file.h>
#include <volchange/common/cloud_io.h>
#include <volchange/common/error.h>
#include <volchange/plugins/plugin_search.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <iostream>

namespace volchange::cli {

namespace {

nlohmann::json describe(const plugins::PortInfo& port) {
  return {{"name", port.name}, {"help", port.help}, {"fields", port.fields}};
}

nlohmann::json describe(const plugins::PluginInfo& info) {
  nlohmann::json j{{"name", info.name},       {"description", info.description}, {"version", info.version},
                   {"abi_version", info.abi_version}, {"path", info.path},  {"actions", nlohmann::json::array()}};
  for (const auto& a : info.actions) {
    nlohmann::json action{{"name", a.name}, {"description", a.description}, {"parameters", nlohmann::json::array()},
                          {"inputs", nlohmann::json::array()}, {"outputs", nlohmann::json::array()}};
    for (const auto& p : a.params) {
      nlohmann::json param{{"name", p.name}, {"type", plugins::paramTypeName(p.type)}, {"default", p.default_value},
                           {"help", p.help}};
      if (p.has_range) param["range"] = {p.min, p.max};
      action["parameters"].push_back(param);
    }
    for (const auto& p : a.inputs) action["inputs"].push_back(describe(p));
    for (const auto& p : a.outputs) action["outputs"].push_back(describe(p));
    j["actions"].push_back(action);
  }
  return j;
}

std::vector<std::string> searchPath(const po::variables_map& vm) {
  std::vector<std::string> dirs = vm.count("path") ? vm["path"].as<std::vector<std::string>>() : std::vector<std::string>{};
  for (auto& d : plugins::pluginSearchPath()) dirs.push_back(d);
  return dirs;
}

po::options_description pathOption() {
  po::options_description o("options");
  o.add_options()("path", po::value<std::vector<std::string>>()->composing(),
                  "a directory searched before VOLCHANGE_PLUGIN_PATH and the install directory (repeatable)");
  return o;
}

int runList(const std::vector<std::string>& args) {
  po::variables_map vm;
  if (!parse("plugins list",
             "Prints as JSON the plugins found in the search path (--path, then VOLCHANGE_PLUGIN_PATH, then the\n"
             "install directory): each plugin's actions, their parameters (type, default, range, help), inputs\n"
             "and outputs, and one message per library that could not be loaded.",
             pathOption(), {}, args, vm))
    return 0;
  const auto dirs = searchPath(vm);
  const plugins::Discovery found = plugins::discoverPlugins(dirs);
  nlohmann::json j{{"search_path", dirs}, {"plugins", nlohmann::json::array()}, {"errors", found.errors}};
  for (const auto& p : found.plugins) j["plugins"].push_back(describe(p->info()));
  std::cout << j.dump(2) << "\n";
  return 0;
}

int runRun(const std::vector<std::string>& args) {
  po::options_description options = pathOption();
  options.add_options()
      ("in", po::value<std::vector<std::string>>()->composing(), "an input cloud, one per input port, in order")
      ("out", po::value<std::string>()->required(), "output directory (created): PORT.FORMAT per output cloud and values.json")
      ("param", po::value<std::vector<std::string>>()->composing(), "NAME=VALUE (repeatable)")
      ("format", po::value<std::string>()->default_value("ply"), "extension of the output clouds: ply, las, pcd, xyz");
  po::variables_map vm;
  if (!parse("plugins run",
             "Runs ACTION of PLUGIN (a name from `volchange plugins list`, or a library path) on the --in clouds.\n"
             "The clouds are read with the first one's shift, so that they share one frame; outputs are\n"
             "written with it restored. values.json holds the numbers the action reported and its report.",
             options, {{"PLUGIN"}, {"ACTION"}}, args, vm))
    return 0;
  const auto plugin = plugins::findPlugin(vm["PLUGIN"].as<std::string>(), searchPath(vm));
  const std::string action = vm["ACTION"].as<std::string>();

  plugins::RunOptions run;
  for (const auto& kv : vm.count("param") ? vm["param"].as<std::vector<std::string>>() : std::vector<std::string>{}) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) throw Error("--param " + kv + ": expected NAME=VALUE");
    run.params[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  const bool quiet = !showProgress(vm);
  run.progress = terminalProgress(!quiet);
  run.log = [quiet](vc_log_level level, const std::string& m) {
    if (!quiet || level != VC_LOG_INFO) std::cerr << plugins::logLevelName(level) << ": " << m << "\n";
  };

  std::vector<PointCloud> clouds;
  ReadOptions read;
  for (const auto& path : vm.count("in") ? vm["in"].as<std::vector<std::string>>() : std::vector<std::string>{}) {
    clouds.push_back(readCloud(path, read));
    read.shift = ShiftPolicy::fixed(clouds.front().shift);
  }
  std::vector<const PointCloud*> inputs;
  for (const auto& c : clouds) inputs.push_back(&c);
  const plugins::RunOutput out = plugin->run(action, inputs, run);

  const std::string dir = vm["out"].as<std::string>();
  std::filesystem::create_directories(dir);
  nlohmann::json values{{"plugin", plugin->info().name}, {"action", action}, {"values", nlohmann::json::object()},
                        {"outputs", nlohmann::json::object()}, {"report", out.report}};
  for (const auto& [name, v] : out.values) values["values"][name] = v;
  for (const auto& [port, cloud] : out.clouds) {
    const std::string path = dir + "/" + port + "." + vm["format"].as<std::string>();
    writeCloud(path, cloud);
    values["outputs"][port] = path;
  }
  writeFileAtomically(dir + "/values.json", [&](std::ostream& s) { s << values.dump(2) << "\n"; });
  if (!out.report.empty()) std::cout << out.report << (out.report.back() == '\n' ? "" : "\n");
  return 0;
}

int runPlugins(const std::vector<std::string>& args) {
  const std::string sub = args.empty() ? "" : args.front();
  const std::vector<std::string> rest(args.begin() + (args.empty() ? 0 : 1), args.end());
  if (sub == "list") return guarded("plugins list", [&] { return runList(rest); });
  if (sub == "run") return guarded("plugins run", [&] { return runRun(rest); });
  const bool help = sub == "--help" || sub == "-h";
  (help ? std::cout : std::cerr)
      << "usage: volchange plugins list [--path DIR]\n"
         "       volchange plugins run PLUGIN ACTION --in A.ply [--in B.ply ...] --out OUTDIR [--param k=v ...]\n";
  return help ? 0 : 2;
}

}  // namespace

VOLCHANGE_COMMAND("plugins", "list the plugins found, or run a plugin's action on clouds", runPlugins);

}  // namespace volchange::cli
