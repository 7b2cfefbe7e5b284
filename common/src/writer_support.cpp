#include "writer_support.h"

#include <volchange/common/error.h>

#include <algorithm>
#include <cctype>

namespace volchange {

void requireFieldSizesMatch(const PointCloud& cloud, const char* writer) {
  for (const auto& f : cloud.fields)
    if (f.values.size() != cloud.size())
      throw Error(std::string(writer) + ": field '" + f.name + "' has " + std::to_string(f.values.size()) +
                  " values for " + std::to_string(cloud.size()) + " points");
}

bool needsDoubleCoordinates(const PointCloud& cloud) {
  return !cloud.shift.isZero() || cloud.source.double_coordinates;
}

std::string singleWordName(const std::string& name, char also) {
  if (name.empty()) return "field";
  std::string out = name;
  std::replace_if(
      out.begin(), out.end(),
      [also](char c) {
        const auto u = static_cast<unsigned char>(c);
        return std::isspace(u) || std::iscntrl(u) || (also && c == also);
      },
      '_');
  return out;
}

}  // namespace volchange
