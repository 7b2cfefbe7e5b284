#include "field_name.h"

#include <algorithm>
#include <cctype>

namespace volchange {

std::string singleWordName(const std::string& name, char also) {
  if (name.empty()) return "field";
  std::string out = name;
  std::replace_if(
      out.begin(), out.end(),
      [also](char c) { return std::isspace(static_cast<unsigned char>(c)) || std::iscntrl(static_cast<unsigned char>(c)) || (also && c == also); },
      '_');
  return out;
}

}  // namespace volchange
