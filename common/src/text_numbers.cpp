#include "text_numbers.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>

namespace volchange {

void splitOnBlanks(std::string_view line, std::vector<std::string_view>& words) {
  words.clear();
  auto blank = [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; };
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && blank(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !blank(line[i])) ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
}

bool parseNumber(std::string_view token, double& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);  // from_chars refuses '+'
  if (token.empty()) return false;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return ec == std::errc() && end == token.data() + token.size();
}

int coordinateDecimals(const PointCloud& cloud) {
  float max_abs = 0.0f;
  for (const auto& p : cloud.points) max_abs = std::max(max_abs, p.cwiseAbs().maxCoeff());
  if (!(max_abs > 0.0f) || !std::isfinite(max_abs)) return 4;
  const double spacing = static_cast<double>(max_abs) * std::ldexp(1.0, -23);
  const int decimals = static_cast<int>(std::ceil(-std::log10(spacing))) + 1;
  return std::clamp(decimals, 4, 15);
}

void appendFixed(std::string& out, double value, int decimals) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, value, std::chars_format::fixed, decimals);
  if (r.ec == std::errc()) {
    out.append(buf, r.ptr);
  } else {  // only for magnitudes near 1e50 and beyond, which no survey has
    const auto g = std::to_chars(buf, buf + sizeof buf, value);
    out.append(buf, g.ptr);
  }
}

void appendFieldValue(std::string& out, double value, FieldType type) {
  char buf[64];
  std::to_chars_result r{};
  switch (type) {
    case FieldType::Float32: r = std::to_chars(buf, buf + sizeof buf, static_cast<float>(value)); break;
    case FieldType::Float64: r = std::to_chars(buf, buf + sizeof buf, value); break;
    case FieldType::UInt64:
      r = std::to_chars(buf, buf + sizeof buf, static_cast<unsigned long long>(std::max(0.0, value)));
      break;
    default:
      r = std::isfinite(value) ? std::to_chars(buf, buf + sizeof buf, static_cast<long long>(std::llround(value)))
                               : std::to_chars(buf, buf + sizeof buf, 0);
      break;
  }
  out.append(buf, r.ptr);
}

}  // namespace volchange
