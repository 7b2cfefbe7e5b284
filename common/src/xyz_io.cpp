#include <volchange/common/xyz_io.h>

#include <volchange/common/error.h>

#include "cloud_builder.h"
#include "file_reader.h"
#include "text_numbers.h"
#include "writer_support.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <ostream>
#include <string_view>

namespace volchange {

namespace {

// Lines before the first data line that may be headers or comments; beyond that the file is not a text cloud.
constexpr int kMaxLeadingLines = 100;

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

bool isCommentPrefix(std::string_view s) { return s.rfind("//", 0) == 0 || s.rfind('#', 0) == 0; }

std::string_view stripCommentPrefix(std::string_view s) {
  s = trim(s);
  while (!s.empty() && (s.front() == '/' || s.front() == '#')) s.remove_prefix(1);
  return trim(s);
}

/// ',' or ';' when the line holds one, else ' ' for runs of blanks.
char separatorOf(std::string_view line) {
  if (line.find(',') != std::string_view::npos) return ',';
  if (line.find(';') != std::string_view::npos) return ';';
  return ' ';
}

/// Splits \p line into \p tokens (trimmed). A trailing separator (some exporters end lines with one)
/// does not make an extra empty column.
void splitTokens(std::string_view line, char sep, std::vector<std::string_view>& tokens) {
  if (sep == ' ') return splitOnBlanks(line, tokens);
  tokens.clear();
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = line.find(sep, start);
    tokens.push_back(trim(line.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start)));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  if (tokens.size() > 1 && tokens.back().empty()) tokens.pop_back();
}

bool allNumbers(const std::vector<std::string_view>& tokens) {
  double v;
  return !tokens.empty() && std::all_of(tokens.begin(), tokens.end(), [&](std::string_view t) { return parseNumber(t, v); });
}

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return std::tolower(c); });
  return out;
}

std::string columnName(std::string_view header_token, std::size_t column) {
  std::string_view t = trim(header_token);
  if (t.size() >= 2 && (t.front() == '"' || t.front() == '\'') && t.back() == t.front()) t = t.substr(1, t.size() - 2);
  std::string name(trim(t));
  std::replace_if(name.begin(), name.end(), [](unsigned char c) { return std::isspace(c); }, '_');
  return name.empty() ? "field_" + std::to_string(column + 1) : name;
}

const char* separatorName(char sep) { return sep == ',' ? "comma" : sep == ';' ? "semicolon" : "whitespace"; }

}  // namespace

PointCloud readXyz(const std::string& path, const ReadOptions& options) {
  FileReader in(path);
  PointCloud cloud;
  cloud.source.path = path;
  cloud.source.format = "xyz";
  cloud.source.double_coordinates = true;  // text holds as many digits as it likes

  // Leading lines up to the first all-numeric one of at least three columns: header and comments.
  struct Leading {
    std::uint64_t line;
    std::string text;
  };
  std::vector<Leading> leading;
  std::vector<std::string_view> tokens;
  std::string_view line;
  char sep = ' ';
  bool have_data = false;
  while (in.readLine(line)) {
    if (trim(line).empty()) continue;
    if (!isCommentPrefix(trim(line))) {
      sep = separatorOf(line);
      splitTokens(line, sep, tokens);
      if (allNumbers(tokens) && tokens.size() != 1) {
        have_data = true;
        break;
      }
      // A single integer is the point count of a PTS file; a single number is no point anyway.
    }
    if (static_cast<int>(leading.size()) == kMaxLeadingLines)
      throw FileError(path, "line " + std::to_string(in.lineNumber()),
                      "expected numeric data (x y z ...) after at most " + std::to_string(kMaxLeadingLines) + " header lines");
    leading.push_back({in.lineNumber(), std::string(line)});
  }
  if (!have_data) {
    // A header alone is an empty cloud; anything else without a single point is not a text cloud.
    std::vector<std::string_view> header_tokens;
    const std::string_view last = leading.empty() ? std::string_view() : stripCommentPrefix(leading.back().text);
    splitTokens(last, separatorOf(last), header_tokens);
    if (!leading.empty() && header_tokens.size() < 3)
      throw FileError(path, "line " + std::to_string(leading.back().line),
                      "expected a header naming at least 3 columns or numeric data (x y z ...)");
    cloud.source.version = "no data lines";
    return cloud;
  }
  const std::size_t columns = tokens.size();
  if (columns < 3)
    throw FileError(path, "line " + std::to_string(in.lineNumber()),
                    "expected at least 3 columns (x y z), found " + std::to_string(columns));

  // The header is the last leading line with one name per column; the other leading lines are comments.
  std::vector<std::string> names(columns);
  bool have_header = false;
  for (auto it = leading.rbegin(); it != leading.rend() && !have_header; ++it) {
    const std::string_view text = stripCommentPrefix(it->text);
    std::vector<std::string_view> header_tokens;
    splitTokens(text, separatorOf(text), header_tokens);
    if (header_tokens.size() != columns || allNumbers(header_tokens)) continue;
    for (std::size_t c = 0; c < columns; ++c) names[c] = columnName(header_tokens[c], c);
    have_header = true;
  }
  std::array<std::size_t, 3> xyz{0, 1, 2};
  if (have_header) {
    std::array<std::size_t, 3> named{columns, columns, columns};
    for (std::size_t c = 0; c < columns; ++c) {
      const std::string n = lower(names[c]);
      if (n.size() == 1 && n[0] >= 'x' && n[0] <= 'z' && named[static_cast<std::size_t>(n[0] - 'x')] == columns)
        named[static_cast<std::size_t>(n[0] - 'x')] = c;
    }
    if (std::none_of(named.begin(), named.end(), [&](std::size_t c) { return c == columns; })) xyz = named;
  }
  std::vector<std::size_t> field_of(columns, columns);
  for (std::size_t c = 0; c < columns; ++c) {
    if (std::find(xyz.begin(), xyz.end(), c) != xyz.end()) continue;
    std::string name = have_header ? names[c] : "field_" + std::to_string(c + 1);
    while (cloud.field(name)) name += "_" + std::to_string(c + 1);
    field_of[c] = cloud.fields.size();
    cloud.fields.push_back(ScalarField{name, FieldType::Float64, {}});
  }
  for (const auto& l : leading)
    if (!have_header || &l != &leading.back())
      cloud.source.warnings.push_back("line " + std::to_string(l.line) + " skipped as a comment");
  cloud.source.version = std::string(separatorName(sep)) + "-separated, " + std::to_string(columns) + " columns" +
                         (have_header ? ", header" : "");

  // A guess from typical line lengths, so that the vectors rarely grow; never more than the file warrants.
  CloudBuilder builder(cloud, path, options, "line", static_cast<std::size_t>(in.remaining() / 32 + 1));
  std::vector<double> values(columns);
  for (bool first = true;; first = false) {
    if (!first) {
      if (!in.readLine(line)) break;
      const std::string_view t = trim(line);
      if (t.empty() || isCommentPrefix(t)) continue;
      splitTokens(line, sep, tokens);
    }
    const std::uint64_t number = in.lineNumber();
    if (tokens.size() != columns)
      throw FileError(path, "line " + std::to_string(number),
                      "expected " + std::to_string(columns) + " " + separatorName(sep) + "-separated values, found " +
                          std::to_string(tokens.size()));
    for (std::size_t c = 0; c < columns; ++c)
      if (!parseNumber(tokens[c], values[c]))
        throw FileError(path, "line " + std::to_string(number),
                        "column " + std::to_string(c + 1) + ": '" + std::string(tokens[c].substr(0, 40)) + "' is not a number");
    if (!builder.add({values[xyz[0]], values[xyz[1]], values[xyz[2]]}, number)) continue;
    for (std::size_t c = 0; c < columns; ++c)
      if (field_of[c] != columns) cloud.fields[field_of[c]].values.push_back(values[c]);
  }
  builder.finish();
  return cloud;
}

void writeXyz(std::ostream& out, const PointCloud& cloud, char separator) {
  requireFieldSizesMatch(cloud, "writeXyz");
  std::string text = std::string("x") + separator + "y" + separator + "z";
  for (const auto& f : cloud.fields) {
    text += separator + singleWordName(f.name, separator);
  }
  text += '\n';
  const int decimals = coordinateDecimals(cloud);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d g = cloud.global(i);
    for (int k = 0; k < 3; ++k) {
      if (k > 0) text += separator;
      appendFixed(text, g[k], decimals);
    }
    for (const auto& f : cloud.fields) {
      text += separator;
      appendFieldValue(text, f.values[i], f.type);
    }
    text += '\n';
    if (text.size() > (std::size_t{1} << 20)) {
      out.write(text.data(), static_cast<std::streamsize>(text.size()));
      text.clear();
    }
  }
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
}

}  // namespace volchange
