#include <volchange/plugins/param_value.h>

#include <volchange/common/error.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace volchange::plugins {

namespace {
Error notA(const std::string& name, const std::string& value, const char* what) {
  return Error("parameter '" + name + "': '" + value + "' is not " + what);
}
}  // namespace

long long parseIntParam(const std::string& name, const std::string& value) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(value.c_str(), &end, 10);
  if (value.empty() || *end != '\0' || errno == ERANGE) throw notA(name, value, "an integer");
  return v;
}

double parseDoubleParam(const std::string& name, const std::string& value) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(value.c_str(), &end);
  if (value.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v)) throw notA(name, value, "a number");
  return v;
}

bool parseBoolParam(const std::string& name, const std::string& value) {
  if (value == "true" || value == "1" || value == "on" || value == "yes") return true;
  if (value == "false" || value == "0" || value == "off" || value == "no") return false;
  throw notA(name, value, "true or false");
}

void checkParamValue(const ParamInfo& p, const std::string& value) {
  double v = 0.0;
  switch (p.type) {
    case VC_PARAM_INT: v = static_cast<double>(parseIntParam(p.name, value)); break;
    case VC_PARAM_DOUBLE: v = parseDoubleParam(p.name, value); break;
    case VC_PARAM_BOOL: parseBoolParam(p.name, value); return;
    case VC_PARAM_STRING: return;
  }
  if (p.has_range && (v < p.min || v > p.max)) {
    std::ostringstream s;
    s << "parameter '" << p.name << "': " << value << " is outside [" << p.min << ", " << p.max << "]";
    throw Error(s.str());
  }
}

}  // namespace volchange::plugins
