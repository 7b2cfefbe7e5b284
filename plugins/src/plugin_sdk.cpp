#include <volchange/plugins/plugin_sdk.h>

#include <volchange/common/error.h>
#include <volchange/plugins/cloud_exchange.h>
#include <volchange/plugins/param_value.h>

#include <new>

namespace volchange::plugins::sdk {

// Everything a vc_result points to; owned through vc_result::internal until releaseResult().
struct ResultStorage {
  std::vector<std::pair<std::string, PointCloud>> clouds;
  std::vector<std::unique_ptr<CloudView>> views;
  std::vector<vc_cloud> c_clouds;
  std::vector<std::string> value_names;
  std::vector<vc_value> c_values;
  std::string report;
  std::string error;

  void publish(vc_result* r) {
    for (auto& [port, cloud] : clouds) {
      views.push_back(std::make_unique<CloudView>(cloud, port));
      c_clouds.push_back(views.back()->get());
    }
    for (std::size_t i = 0; i < value_names.size(); ++i) c_values[i].name = value_names[i].c_str();
    r->outputs = c_clouds.data();
    r->output_count = c_clouds.size();
    r->values = c_values.data();
    r->value_count = c_values.size();
    r->report = report.empty() ? nullptr : report.c_str();
  }
};

ActionContext::ActionContext(const vc_run_args& args) : args_(args) {
  for (std::size_t i = 0; i < args.input_count; ++i)
    inputs_.push_back(toPointCloud(args.inputs[i], "input " + std::to_string(i)));
  for (std::size_t i = 0; i < args.param_count; ++i)
    params_.emplace_back(args.params[i].name ? args.params[i].name : "", args.params[i].value ? args.params[i].value : "");
}

const PointCloud& ActionContext::input(std::size_t i) const {
  if (i >= inputs_.size())
    throw Error("input " + std::to_string(i) + " missing: the host passed " + std::to_string(inputs_.size()));
  return inputs_[i];
}

const std::string& ActionContext::param(const std::string& name) const {
  for (const auto& [n, v] : params_)
    if (n == name) return v;
  throw Error("parameter '" + name + "' was not passed by the host");
}

long long ActionContext::integer(const std::string& name) const { return parseIntParam(name, param(name)); }
double ActionContext::number(const std::string& name) const { return parseDoubleParam(name, param(name)); }
bool ActionContext::flag(const std::string& name) const { return parseBoolParam(name, param(name)); }

ProgressCallback ActionContext::progress() const {
  if (!args_.progress) return {};
  const vc_progress_fn fn = args_.progress;
  void* user = args_.user;
  return [fn, user](const std::string& stage, double fraction) { return fn(user, stage.c_str(), fraction) != 0; };
}

void ActionContext::log(vc_log_level level, const std::string& message) const {
  if (args_.log) args_.log(args_.user, level, message.c_str());
}

void ActionResult::addCloud(const std::string& port, PointCloud cloud) {
  storage_.clouds.emplace_back(port, std::move(cloud));
}

void ActionResult::addValue(const std::string& name, double value) {
  storage_.value_names.push_back(name);
  storage_.c_values.push_back({nullptr, value});
}

void ActionResult::setReport(const std::string& report) { storage_.report = report; }

vc_status runAction(const vc_run_args* args, vc_result* result, const ActionBody& body) noexcept {
  if (!result) return VC_ERROR;
  *result = vc_result{};
  ResultStorage* storage = nullptr;
  bool cancelled = false;
  try {
    storage = new ResultStorage;
    result->internal = storage;
    if (!args) throw Error("no run arguments");
    ActionContext context(*args);
    ActionResult out(*storage);
    body(context, out);
    storage->publish(result);
    return VC_OK;
  } catch (const Cancelled& e) {
    cancelled = true;
    if (storage) storage->error = e.what();
  } catch (const std::bad_alloc&) {
    if (storage) storage->error = "out of memory";
  } catch (const std::exception& e) {
    if (storage) storage->error = e.what();
  } catch (...) {
    if (storage) storage->error = "unknown exception in the plugin";
  }
  if (!storage) return VC_ERROR;
  storage->clouds.clear();
  result->error = storage->error.c_str();
  return cancelled ? VC_CANCELLED : VC_ERROR;
}

void releaseResult(vc_result* result) {
  if (!result) return;
  delete static_cast<ResultStorage*>(result->internal);
  *result = vc_result{};
}

}  // namespace volchange::plugins::sdk
