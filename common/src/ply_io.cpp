#include <volchange/common/ply_io.h>

#include <volchange/common/error.h>

#include "binary_values.h"
#include "cloud_builder.h"
#include "file_reader.h"
#include "text_numbers.h"
#include "writer_support.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <limits>
#include <ostream>
#include <string_view>

namespace volchange {

namespace {

enum class PlyEncoding { Ascii, BinaryLittleEndian, BinaryBigEndian };

struct PlyProperty {
  std::string name;
  FieldType type = FieldType::Float32;
  bool is_list = false;
  FieldType count_type = FieldType::UInt8;  // lists only
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;

  bool hasList() const {
    return std::any_of(properties.begin(), properties.end(), [](const PlyProperty& p) { return p.is_list; });
  }
  /// Bytes of one binary row; for rows with lists, the smallest possible (every list empty).
  std::uint64_t minRowBytes() const {
    std::uint64_t n = 0;
    for (const auto& p : properties) n += fieldTypeSize(p.is_list ? p.count_type : p.type);
    return n;
  }
};

struct PlyHeader {
  PlyEncoding encoding = PlyEncoding::Ascii;
  std::string format_line;  // "binary_little_endian 1.0", for SourceInfo::version
  std::vector<PlyElement> elements;
};

// The PLY spec's names and the sized aliases (int8 ... float64) that later writers use.
constexpr std::array<std::pair<std::string_view, FieldType>, 18> kPlyTypes{{
    {"char", FieldType::Int8},     {"int8", FieldType::Int8},       {"uchar", FieldType::UInt8},
    {"uint8", FieldType::UInt8},   {"short", FieldType::Int16},     {"int16", FieldType::Int16},
    {"ushort", FieldType::UInt16}, {"uint16", FieldType::UInt16},   {"int", FieldType::Int32},
    {"int32", FieldType::Int32},   {"uint", FieldType::UInt32},     {"uint32", FieldType::UInt32},
    {"float", FieldType::Float32}, {"float32", FieldType::Float32}, {"double", FieldType::Float64},
    {"float64", FieldType::Float64}, {"int64", FieldType::Int64},   {"uint64", FieldType::UInt64},
}};

const std::string kTypeNames = "char, uchar, short, ushort, int, uint, float, double (or int8 ... float64)";

bool plyTypeFromName(std::string_view name, FieldType& type) {
  for (const auto& [n, t] : kPlyTypes)
    if (n == name) {
      type = t;
      return true;
    }
  return false;
}

/// The classic spec name, which every PLY reader knows. 64-bit integers are outside the spec (most
/// readers, CloudCompare's included, refuse "int64"), so they go out as double: exact up to 2^53.
const char* plyTypeNameForWriting(FieldType type) {
  switch (type) {
    case FieldType::Int8: return "char";
    case FieldType::UInt8: return "uchar";
    case FieldType::Int16: return "short";
    case FieldType::UInt16: return "ushort";
    case FieldType::Int32: return "int";
    case FieldType::UInt32: return "uint";
    case FieldType::Float32: return "float";
    case FieldType::Int64:
    case FieldType::UInt64:
    case FieldType::Float64: break;
  }
  return "double";
}

FieldType plyStorageType(FieldType type) {
  return type == FieldType::Int64 || type == FieldType::UInt64 ? FieldType::Float64 : type;
}

bool parseCount(std::string_view s, std::uint64_t& value) {
  if (s.empty() || s.size() > 19) return false;
  value = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
    value = value * 10 + static_cast<std::uint64_t>(c - '0');
  }
  return true;
}

PlyHeader parseHeader(FileReader& in) {
  const std::string& path = in.path();
  auto fail = [&](const std::string& what) -> FileError {
    return FileError(path, "header line " + std::to_string(in.lineNumber()), what);
  };
  std::string_view line;
  if (!in.readLine(line) || line != "ply")
    throw FileError(path, "header", "not a PLY file: the first line must be 'ply'");
  PlyHeader header;
  bool have_format = false;
  std::vector<std::string_view> w;
  for (;;) {
    if (!in.readLine(line))
      throw FileError(path, "header", "the file ends before 'end_header' (truncated or not a PLY file)");
    splitOnBlanks(line, w);
    if (w.empty()) continue;
    const std::string_view key = w[0];
    if (key == "end_header") break;
    if (key == "comment" || key == "obj_info") continue;
    if (key == "format") {
      if (w.size() != 3) throw fail("expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
      if (w[1] == "ascii") header.encoding = PlyEncoding::Ascii;
      else if (w[1] == "binary_little_endian") header.encoding = PlyEncoding::BinaryLittleEndian;
      else if (w[1] == "binary_big_endian") header.encoding = PlyEncoding::BinaryBigEndian;
      else throw fail("unknown format '" + std::string(w[1]) + "': expected ascii, binary_little_endian or binary_big_endian");
      header.format_line = std::string(w[1]) + " " + std::string(w[2]);
      have_format = true;
    } else if (key == "element") {
      PlyElement e;
      if (w.size() != 3 || !parseCount(w[2], e.count))
        throw fail("expected 'element NAME COUNT' with a non-negative integer count");
      e.name = std::string(w[1]);
      header.elements.push_back(std::move(e));
    } else if (key == "property") {
      if (header.elements.empty()) throw fail("'property' before any 'element'");
      PlyProperty p;
      if (w.size() == 5 && w[1] == "list") {
        p.is_list = true;
        if (!plyTypeFromName(w[2], p.count_type) || !plyTypeFromName(w[3], p.type))
          throw fail("unknown type in list property '" + std::string(w[4]) +
                     "': expected " + kTypeNames);
        if (p.count_type == FieldType::Float32 || p.count_type == FieldType::Float64)
          throw fail("list property '" + std::string(w[4]) + "' has a floating-point count type");
        p.name = std::string(w[4]);
      } else if (w.size() == 3) {
        if (!plyTypeFromName(w[1], p.type))
          throw fail("unknown property type '" + std::string(w[1]) + "' for '" + std::string(w[2]) +
                     "': expected " + kTypeNames);
        p.name = std::string(w[2]);
      } else {
        throw fail("expected 'property TYPE NAME' or 'property list COUNT_TYPE ITEM_TYPE NAME'");
      }
      header.elements.back().properties.push_back(std::move(p));
    } else {
      throw fail("unexpected '" + std::string(key) + "': expected format, element, property, comment or end_header");
    }
  }
  if (!have_format) throw FileError(path, "header", "no 'format' line");
  return header;
}

/// Where the vertex element's properties go: coordinates or a scalar field.
struct VertexLayout {
  std::size_t element = 0;
  std::array<std::size_t, 3> xyz{};                 // property indices of x, y, z
  std::vector<std::size_t> field_of;                // property index -> field index, or kNoField
  std::vector<std::size_t> offset;                  // property index -> byte offset in a binary row
  std::size_t row_bytes = 0;
};
constexpr std::size_t kNoField = std::numeric_limits<std::size_t>::max();

VertexLayout vertexLayout(const std::string& path, const PlyHeader& header, PointCloud& cloud) {
  VertexLayout layout;
  const auto it = std::find_if(header.elements.begin(), header.elements.end(),
                               [](const PlyElement& e) { return e.name == "vertex"; });
  if (it == header.elements.end()) throw FileError(path, "header", "no 'element vertex': nothing to read as points");
  layout.element = static_cast<std::size_t>(it - header.elements.begin());
  const PlyElement& v = *it;
  std::array<bool, 3> found{};
  for (std::size_t i = 0; i < v.properties.size(); ++i) {
    const PlyProperty& p = v.properties[i];
    if (p.is_list)
      throw FileError(path, "header",
                      "vertex property '" + p.name + "' is a list: only scalar vertex properties can be read");
    for (std::size_t j = 0; j < i; ++j)
      if (v.properties[j].name == p.name) throw FileError(path, "header", "vertex property '" + p.name + "' appears twice");
    layout.offset.push_back(layout.row_bytes);
    layout.row_bytes += fieldTypeSize(p.type);
    const int axis = p.name == "x" ? 0 : p.name == "y" ? 1 : p.name == "z" ? 2 : -1;
    if (axis >= 0) {
      layout.xyz[static_cast<std::size_t>(axis)] = i;
      found[static_cast<std::size_t>(axis)] = true;
      layout.field_of.push_back(kNoField);
    } else {
      layout.field_of.push_back(cloud.fields.size());
      cloud.fields.push_back(ScalarField{p.name, p.type, {}});
    }
  }
  if (!found[0] || !found[1] || !found[2])
    throw FileError(path, "header", "the vertex element lacks an x, y or z property");
  return layout;
}

/// Refuses counts the file cannot hold before anything is allocated for them.
void checkCountsFitFile(const std::string& path, const PlyHeader& header, std::size_t vertex_element,
                        std::uint64_t remaining) {
  const bool ascii = header.encoding == PlyEncoding::Ascii;
  std::uint64_t needed = 0;
  for (std::size_t i = 0; i <= vertex_element; ++i) {
    const PlyElement& e = header.elements[i];
    // An ascii row is at least one character and a separator per value (the last row may lack its newline).
    const std::uint64_t row = ascii ? 2 * std::max<std::uint64_t>(1, e.properties.size()) : e.minRowBytes();
    if (row == 0) continue;
    if (e.count > (remaining + 1) / row || needed > remaining + 1 - e.count * row)
      throw FileError(path, "header",
                      "element '" + e.name + "' declares " + std::to_string(e.count) + " rows, more than the " +
                          std::to_string(remaining) + " bytes after the header can hold (truncated file or wrong count)");
    needed += e.count * row;
  }
}

FileError truncated(const std::string& path, const PlyElement& e, std::uint64_t row) {
  return FileError(path, e.name + " " + std::to_string(row), "the file ends early (truncated?)");
}

void skipBinaryElement(FileReader& in, const PlyElement& e, bool swap) {
  if (!e.hasList()) {
    if (!in.skip(e.count * e.minRowBytes())) throw truncated(in.path(), e, 0);
    return;
  }
  char count_bytes[8];
  for (std::uint64_t r = 0; r < e.count; ++r)
    for (const auto& p : e.properties) {
      if (!p.is_list) {
        if (!in.skip(fieldTypeSize(p.type))) throw truncated(in.path(), e, r);
        continue;
      }
      if (!in.read(count_bytes, fieldTypeSize(p.count_type))) throw truncated(in.path(), e, r);
      const double n = decodeValue(count_bytes, p.count_type, swap);
      if (n < 0) throw FileError(in.path(), e.name + " " + std::to_string(r), "negative list length in '" + p.name + "'");
      if (!in.skip(static_cast<std::uint64_t>(n) * fieldTypeSize(p.type))) throw truncated(in.path(), e, r);
    }
}

void skipAsciiElement(FileReader& in, const PlyElement& e) {
  std::string_view line;
  for (std::uint64_t r = 0; r < e.count; ++r)
    if (!in.readLine(line)) throw truncated(in.path(), e, r);
}

/// Writes value(r) as \p type at dst + r * stride for r in [0, rows): double and float without byte swap
/// (the coordinates and most fields) stored directly, the rest through encodeValue, with the same bytes.
template <typename Value>
void encodeColumn(char* dst, std::size_t stride, std::size_t rows, FieldType type, bool swap, const Value& value) {
  if (!swap && type == FieldType::Float64) {
    for (std::size_t r = 0; r < rows; ++r) {
      const double v = value(r);
      std::memcpy(dst + r * stride, &v, sizeof v);
    }
  } else if (!swap && type == FieldType::Float32) {
    for (std::size_t r = 0; r < rows; ++r) {
      const float v = static_cast<float>(value(r));
      std::memcpy(dst + r * stride, &v, sizeof v);
    }
  } else {
    for (std::size_t r = 0; r < rows; ++r) encodeValue(dst + r * stride, value(r), type, swap);
  }
}

/// The value of \p type at src + r * stride as a double, for r in [0, rows), passed to take(r, value);
/// the counterpart of encodeColumn.
template <typename Take>
void decodeColumn(const char* src, std::size_t stride, std::size_t rows, FieldType type, bool swap, const Take& take) {
  if (!swap && type == FieldType::Float64) {
    for (std::size_t r = 0; r < rows; ++r) {
      double v;
      std::memcpy(&v, src + r * stride, sizeof v);
      take(r, v);
    }
  } else if (!swap && type == FieldType::Float32) {
    for (std::size_t r = 0; r < rows; ++r) {
      float v;
      std::memcpy(&v, src + r * stride, sizeof v);
      take(r, static_cast<double>(v));
    }
  } else {
    for (std::size_t r = 0; r < rows; ++r) take(r, decodeValue(src + r * stride, type, swap));
  }
}

void readBinaryVertices(FileReader& in, const PlyElement& e, const VertexLayout& layout, bool swap,
                        CloudBuilder& builder, std::vector<std::vector<double>*>& field_values) {
  const std::size_t stride = layout.row_bytes;
  const std::size_t chunk_rows = std::max<std::size_t>(1, (std::size_t{4} << 20) / stride);
  std::vector<char> chunk(std::min<std::uint64_t>(chunk_rows, e.count) * stride);
  std::array<FieldType, 3> xyz_type{};
  std::array<std::size_t, 3> xyz_offset{};
  for (std::size_t k = 0; k < 3; ++k) {
    xyz_type[k] = e.properties[layout.xyz[k]].type;
    xyz_offset[k] = layout.offset[layout.xyz[k]];
  }
  std::vector<Eigen::Vector3d> xyz(chunk.size() / stride);
  std::vector<std::size_t> kept_rows;  // of the chunk, those the builder took
  std::size_t kept = 0;
  for (std::uint64_t first = 0; first < e.count; first += chunk_rows) {
    const std::size_t rows = static_cast<std::size_t>(std::min<std::uint64_t>(chunk_rows, e.count - first));
    if (!in.read(chunk.data(), rows * stride)) throw truncated(in.path(), e, first);
    for (std::size_t k = 0; k < 3; ++k)
      decodeColumn(chunk.data() + xyz_offset[k], stride, rows, xyz_type[k], swap,
                   [&](std::size_t r, double v) { xyz[r][static_cast<Eigen::Index>(k)] = v; });
    kept_rows.clear();
    for (std::size_t r = 0; r < rows; ++r)
      if (builder.add(xyz[r], first + r)) kept_rows.push_back(r);
    for (std::size_t i = 0; i < layout.field_of.size(); ++i) {
      if (layout.field_of[i] == kNoField) continue;
      double* values = field_values[layout.field_of[i]]->data() + kept;
      for (std::size_t j = 0; j < kept_rows.size(); ++j)
        values[j] = decodeValue(chunk.data() + kept_rows[j] * stride + layout.offset[i], e.properties[i].type, swap);
    }
    kept += kept_rows.size();
  }
}

void readAsciiVertices(FileReader& in, const PlyElement& e, const VertexLayout& layout, CloudBuilder& builder,
                       std::vector<std::vector<double>*>& field_values) {
  const std::string& path = in.path();
  std::vector<std::string_view> words;
  std::vector<double> values(e.properties.size());
  std::string_view line;
  std::size_t kept = 0;
  for (std::uint64_t v = 0; v < e.count; ++v) {
    if (!in.readLine(line)) throw truncated(path, e, v);
    splitOnBlanks(line, words);
    auto where = [&] { return "line " + std::to_string(in.lineNumber()); };
    if (words.size() != e.properties.size())
      throw FileError(path, where(), "vertex " + std::to_string(v) + ": expected " + std::to_string(e.properties.size()) +
                                       " values, found " + std::to_string(words.size()));
    for (std::size_t i = 0; i < words.size(); ++i) {
      if (!parseNumber(words[i], values[i]))
        throw FileError(path, where(), "vertex " + std::to_string(v) + ": '" + std::string(words[i].substr(0, 40)) +
                                         "' is not a number (property '" + e.properties[i].name + "')");
      // A float property holds the float nearest the text, as the binary encodings would.
      if (e.properties[i].type == FieldType::Float32) values[i] = static_cast<float>(values[i]);
    }
    if (!builder.add({values[layout.xyz[0]], values[layout.xyz[1]], values[layout.xyz[2]]}, v)) continue;
    for (std::size_t i = 0; i < values.size(); ++i)
      if (layout.field_of[i] != kNoField) (*field_values[layout.field_of[i]])[kept] = values[i];
    ++kept;
  }
}

}  // namespace

PointCloud readPly(const std::string& path, const ReadOptions& options) {
  FileReader in(path);
  const PlyHeader header = parseHeader(in);
  PointCloud cloud;
  cloud.source.path = path;
  cloud.source.format = "ply";
  cloud.source.version = header.format_line;
  const VertexLayout layout = vertexLayout(path, header, cloud);
  const PlyElement& vertices = header.elements[layout.element];
  cloud.source.double_coordinates = vertices.properties[layout.xyz[0]].type == FieldType::Float64;
  checkCountsFitFile(path, header, layout.element, in.remaining());

  const bool ascii = header.encoding == PlyEncoding::Ascii;
  const bool swap = (header.encoding == PlyEncoding::BinaryBigEndian) != kHostBigEndian;
  for (std::size_t i = 0; i < layout.element; ++i) {
    if (ascii) skipAsciiElement(in, header.elements[i]);
    else skipBinaryElement(in, header.elements[i], swap);
  }

  const auto count = static_cast<std::size_t>(vertices.count);
  std::vector<std::vector<double>*> field_values;
  for (auto& f : cloud.fields) {
    f.values.resize(count);
    field_values.push_back(&f.values);
  }
  CloudBuilder builder(cloud, path, options, "vertex", count);
  if (ascii) readAsciiVertices(in, vertices, layout, builder, field_values);
  else readBinaryVertices(in, vertices, layout, swap, builder, field_values);
  for (auto& f : cloud.fields) f.values.resize(cloud.points.size());
  builder.finish();

  for (std::size_t i = 0; i < header.elements.size(); ++i)
    if (i != layout.element && header.elements[i].count > 0)
      cloud.source.warnings.push_back("skipped element '" + header.elements[i].name + "' (" +
                                      std::to_string(header.elements[i].count) + " rows): only vertices are read");
  return cloud;
}

void writePly(std::ostream& out, const PointCloud& cloud, const WriteOptions& options) {
  requireFieldSizesMatch(cloud, "writePly");
  // Global coordinates in double whenever a float could not hold them (or the source had doubles).
  const bool double_xyz = needsDoubleCoordinates(cloud);
  const FieldType xyz_type = double_xyz ? FieldType::Float64 : FieldType::Float32;

  std::string header = "ply\nformat ";
  switch (options.ply_encoding) {
    case WriteOptions::PlyEncoding::Ascii: header += "ascii 1.0\n"; break;
    case WriteOptions::PlyEncoding::BinaryBigEndian: header += "binary_big_endian 1.0\n"; break;
    case WriteOptions::PlyEncoding::BinaryLittleEndian: header += "binary_little_endian 1.0\n"; break;
  }
  header += "comment written by volchange\nelement vertex " + std::to_string(cloud.size()) + "\n";
  for (const char* axis : {"x", "y", "z"}) header += std::string("property ") + plyTypeNameForWriting(xyz_type) + " " + axis + "\n";
  for (const auto& f : cloud.fields) {
    header += std::string("property ") + plyTypeNameForWriting(f.type) + " " + singleWordName(f.name) + "\n";
  }
  header += "end_header\n";
  out.write(header.data(), static_cast<std::streamsize>(header.size()));

  if (options.ply_encoding == WriteOptions::PlyEncoding::Ascii) {
    const int decimals = coordinateDecimals(cloud);
    std::string text;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const Eigen::Vector3d g = cloud.global(i);
      for (int k = 0; k < 3; ++k) {
        if (double_xyz) appendFixed(text, g[k], decimals);
        else appendFieldValue(text, g[k], FieldType::Float32);
        text += ' ';
      }
      for (const auto& f : cloud.fields) {
        appendFieldValue(text, f.values[i], plyStorageType(f.type));
        text += ' ';
      }
      text.back() = '\n';
      if (text.size() > (std::size_t{1} << 20)) {
        out.write(text.data(), static_cast<std::streamsize>(text.size()));
        text.clear();
      }
    }
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    return;
  }

  const bool swap = (options.ply_encoding == WriteOptions::PlyEncoding::BinaryBigEndian) != kHostBigEndian;
  std::vector<FieldType> types;
  std::size_t stride = 3 * fieldTypeSize(xyz_type);
  for (const auto& f : cloud.fields) {
    types.push_back(plyStorageType(f.type));
    stride += fieldTypeSize(types.back());
  }
  const std::size_t chunk_rows = std::max<std::size_t>(1, (std::size_t{4} << 20) / stride);
  std::vector<char> chunk(std::min(chunk_rows, std::max<std::size_t>(1, cloud.size())) * stride);
  for (std::size_t first = 0; first < cloud.size(); first += chunk_rows) {
    const std::size_t rows = std::min(chunk_rows, cloud.size() - first);
    // Column by column: one type a loop, where the row-by-row loop chose the type of every value.
    std::size_t offset = 0;
    for (int k = 0; k < 3; ++k, offset += fieldTypeSize(xyz_type)) {
      const double shift = cloud.shift[k];
      encodeColumn(chunk.data() + offset, stride, rows, xyz_type, swap,
                   [&](std::size_t r) { return static_cast<double>(cloud.points[first + r][k]) + shift; });
    }
    for (std::size_t j = 0; j < types.size(); offset += fieldTypeSize(types[j]), ++j) {
      const double* values = cloud.fields[j].values.data() + first;
      encodeColumn(chunk.data() + offset, stride, rows, types[j], swap, [&](std::size_t r) { return values[r]; });
    }
    out.write(chunk.data(), static_cast<std::streamsize>(rows * stride));
  }
}

}  // namespace volchange
