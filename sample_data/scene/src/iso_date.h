#pragma once
// ISO calendar dates as day numbers, for the survey dates and the days between them.

#include <string>

namespace volchange::scene::detail {

/// Days since 1970-01-01 of "yyyy-mm-dd"; throws volchange::Error on anything else.
long daysFromIsoDate(const std::string& iso);
std::string isoDateFromDays(long days);

}  // namespace volchange::scene::detail
