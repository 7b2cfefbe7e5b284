#pragma once
/// \file
/// Parameter values travel as text; one parser on both sides of the ABI, so a value the host accepted
/// is read alike by the plugin.

#include <volchange/plugins/plugin.h>

#include <string>

namespace volchange::plugins {

/// Each throws volchange::Error "parameter 'NAME': 'VALUE' is not an integer" (number, true/false).
long long parseIntParam(const std::string& name, const std::string& value);
double parseDoubleParam(const std::string& name, const std::string& value);
bool parseBoolParam(const std::string& name, const std::string& value);

/// Checks \p value against \p param's type and range; throws volchange::Error saying which.
void checkParamValue(const ParamInfo& param, const std::string& value);

}  // namespace volchange::plugins
