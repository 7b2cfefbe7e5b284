#include <volchange/plugins/plugin.h>

#include <volchange/common/error.h>
#include <volchange/plugins/cloud_exchange.h>
#include <volchange/plugins/param_value.h>

#include <dlfcn.h>

#include <set>

namespace volchange::plugins {

namespace {

std::string text(const char* s) { return s ? s : ""; }

std::vector<std::string> fieldNames(const vc_port_desc& port) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < port.field_count && port.fields; ++i) out.push_back(text(port.fields[i]));
  return out;
}

std::vector<PortInfo> ports(const vc_port_desc* p, std::size_t n) {
  std::vector<PortInfo> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back({text(p[i].name), text(p[i].help), fieldNames(p[i])});
  return out;
}

// A descriptor is foreign data: everything the host later dereferences blindly is checked once here.
PluginInfo readDescriptor(const std::string& path, const vc_plugin& d) {
  auto bad = [&](const std::string& what) { return FileError(path, "plugin descriptor", what); };
  if (!d.name || !*d.name) throw bad("the plugin has no name");
  if (!d.release_result) throw bad("release_result is missing");
  if (d.action_count > 0 && !d.actions) throw bad("actions announced but missing");
  PluginInfo info{path, d.name, text(d.description), text(d.version), d.abi_version, {}};
  std::set<std::string> action_names;
  for (std::size_t a = 0; a < d.action_count; ++a) {
    const vc_action& act = d.actions[a];
    if (!act.name || !*act.name) throw bad("action " + std::to_string(a) + " has no name");
    const std::string where = "action '" + std::string(act.name) + "'";
    if (!action_names.insert(act.name).second) throw bad(where + " is declared twice");
    if (!act.run) throw bad(where + " has no run function");
    if ((act.param_count && !act.params) || (act.input_count && !act.inputs) || (act.output_count && !act.outputs))
      throw bad(where + ": parameters or ports announced but missing");
    ActionInfo ai{act.name, text(act.description), {}, ports(act.inputs, act.input_count),
                  ports(act.outputs, act.output_count)};
    for (std::size_t p = 0; p < act.param_count; ++p) {
      const vc_param_desc& pd = act.params[p];
      if (!pd.name || !*pd.name) throw bad(where + ": parameter " + std::to_string(p) + " has no name");
      ParamInfo pi{pd.name, pd.type, text(pd.default_value), pd.min <= pd.max, pd.min, pd.max, text(pd.help)};
      if (pd.type < VC_PARAM_INT || pd.type > VC_PARAM_STRING)
        throw bad(where + ": parameter '" + pi.name + "' has an unknown type");
      try {
        checkParamValue(pi, pi.default_value);
      } catch (const Error& e) {
        throw bad(where + ": default of " + e.what());
      }
      ai.params.push_back(std::move(pi));
    }
    info.actions.push_back(std::move(ai));
  }
  return info;
}

struct ProgressBridge {
  const RunOptions* options;
  bool cancelled = false;
};

int progressTrampoline(void* user, const char* stage, double fraction) {
  auto* bridge = static_cast<ProgressBridge*>(user);
  if (!bridge->options->progress) return 1;
  try {
    if (!bridge->options->progress(text(stage), fraction)) bridge->cancelled = true;
  } catch (...) {
    bridge->cancelled = true;  // nothing may unwind through the plugin's frames
  }
  return bridge->cancelled ? 0 : 1;
}

void logTrampoline(void* user, vc_log_level level, const char* message) {
  auto* bridge = static_cast<ProgressBridge*>(user);
  if (!bridge->options->log) return;
  try {
    bridge->options->log(level, text(message));
  } catch (...) {
  }
}

}  // namespace

const char* paramTypeName(vc_param_type type) {
  switch (type) {
    case VC_PARAM_INT: return "int";
    case VC_PARAM_DOUBLE: return "double";
    case VC_PARAM_BOOL: return "bool";
    case VC_PARAM_STRING: return "string";
  }
  return "unknown";
}

const char* logLevelName(vc_log_level level) {
  switch (level) {
    case VC_LOG_INFO: return "info";
    case VC_LOG_WARNING: return "warning";
    case VC_LOG_ERROR: return "error";
  }
  return "log";
}

const ParamInfo* ActionInfo::param(const std::string& n) const {
  for (const auto& p : params)
    if (p.name == n) return &p;
  return nullptr;
}

const ActionInfo* PluginInfo::action(const std::string& n) const {
  for (const auto& a : actions)
    if (a.name == n) return &a;
  return nullptr;
}

const PointCloud& RunOutput::cloud(const std::string& port) const {
  for (const auto& [name, c] : clouds)
    if (name == port) return c;
  throw Error("the plugin returned no cloud '" + port + "'");
}

double RunOutput::value(const std::string& name) const {
  for (const auto& [n, v] : values)
    if (n == name) return v;
  throw Error("the plugin returned no value '" + name + "'");
}

std::shared_ptr<Plugin> Plugin::load(const std::string& path) {
  dlerror();
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw FileError(path, "", std::string("cannot load the library: ") + text(dlerror()));
  try {
    dlerror();
    void* symbol = dlsym(handle, VOLCHANGE_PLUGIN_ENTRY_NAME);
    if (!symbol)
      throw FileError(path, "", "not a volchange plugin: it exports no symbol " VOLCHANGE_PLUGIN_ENTRY_NAME);
    auto entry = reinterpret_cast<vc_plugin_entry_fn>(symbol);
    const vc_plugin* descriptor = entry();
    if (!descriptor) throw FileError(path, "", VOLCHANGE_PLUGIN_ENTRY_NAME "() returned no descriptor");
    if (descriptor->abi_version != VOLCHANGE_PLUGIN_ABI_VERSION)
      throw FileError(path, "", "built for plugin ABI version " + std::to_string(descriptor->abi_version) +
                                    ", this host supports version " +
                                    std::to_string(VOLCHANGE_PLUGIN_ABI_VERSION) + ": rebuild the plugin");
    PluginInfo info = readDescriptor(path, *descriptor);
    return std::shared_ptr<Plugin>(new Plugin(handle, descriptor, std::move(info)));
  } catch (...) {
    dlclose(handle);
    throw;
  }
}

Plugin::Plugin(void* handle, const vc_plugin* descriptor, PluginInfo info)
    : handle_(handle), descriptor_(descriptor), info_(std::move(info)) {}

Plugin::~Plugin() { dlclose(handle_); }

RunOutput Plugin::run(const std::string& action_name, const std::vector<const PointCloud*>& inputs,
                      const RunOptions& options) const {
  const std::string who = "plugin " + info_.name + ", action " + action_name;
  const ActionInfo* action = info_.action(action_name);
  std::size_t index = 0;
  for (; action && index < descriptor_->action_count; ++index)
    if (action_name == descriptor_->actions[index].name) break;
  if (!action) {
    std::string known;
    for (const auto& a : info_.actions) known += (known.empty() ? "" : ", ") + a.name;
    throw Error("plugin " + info_.name + " has no action '" + action_name + "' (it has: " + known + ")");
  }
  if (inputs.size() != action->inputs.size()) {
    std::string names;
    for (const auto& p : action->inputs) names += (names.empty() ? "" : ", ") + p.name;
    throw Error(who + ": needs " + std::to_string(action->inputs.size()) + " input clouds (" + names + "), got " +
                std::to_string(inputs.size()));
  }
  for (const auto& [name, value] : options.params) {
    const ParamInfo* p = action->param(name);
    if (!p) {
      std::string names;
      for (const auto& q : action->params) names += (names.empty() ? "" : ", ") + q.name;
      throw Error(who + ": unknown parameter '" + name + "' (known: " + names + ")");
    }
    try {
      checkParamValue(*p, value);
    } catch (const Error& e) {
      throw Error(who + ": " + e.what());
    }
  }

  std::vector<CloudView> views;
  std::vector<vc_cloud> cinputs;
  views.reserve(inputs.size());
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    if (!inputs[i]) throw Error(who + ": input " + action->inputs[i].name + " is null");
    views.emplace_back(*inputs[i], action->inputs[i].name);
    cinputs.push_back(views.back().get());
  }
  std::vector<vc_param_value> cparams;
  for (const auto& p : action->params) {
    auto given = options.params.find(p.name);
    cparams.push_back({p.name.c_str(), given != options.params.end() ? given->second.c_str() : p.default_value.c_str()});
  }
  ProgressBridge bridge{&options};
  const vc_run_args args{cinputs.data(), cinputs.size(), cparams.data(), cparams.size(),
                         progressTrampoline, logTrampoline, &bridge};
  vc_result result{};
  const vc_status status = descriptor_->actions[index].run(&args, &result);

  // Copy out first, release always, and only then throw.
  RunOutput out;
  std::string failure;
  if (status == VC_OK) {
    try {
      if (result.output_count != action->outputs.size())
        throw Error(who + ": returned " + std::to_string(result.output_count) + " clouds, declared " +
                    std::to_string(action->outputs.size()));
      if ((result.output_count && !result.outputs) || (result.value_count && !result.values))
        throw Error(who + ": outputs announced but missing");
      for (std::size_t i = 0; i < result.output_count; ++i)
        out.clouds.emplace_back(action->outputs[i].name,
                                toPointCloud(result.outputs[i], who + ": output " + action->outputs[i].name));
      for (std::size_t i = 0; i < result.value_count; ++i)
        out.values.emplace_back(text(result.values[i].name), result.values[i].value);
      out.report = text(result.report);
    } catch (const Error& e) {
      failure = e.what();
    }
  } else {
    failure = result.error && *result.error ? text(result.error) : std::string("failed without a message");
  }
  descriptor_->release_result(&result);
  if (status == VC_CANCELLED || (status != VC_OK && bridge.cancelled)) throw Cancelled();
  if (!failure.empty()) throw Error(status == VC_OK ? failure : who + ": " + failure);
  return out;
}

}  // namespace volchange::plugins
