#include <volchange/common/pcd_io.h>

#include <volchange/common/error.h>

#include "binary_values.h"
#include "cloud_builder.h"
#include "file_reader.h"
#include "text_numbers.h"
#include "writer_support.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

namespace volchange {

namespace {

/// A PCD field as its header describes it.
struct PcdField {
  std::string name;
  FieldType type = FieldType::Float32;
  std::uint32_t count = 1;
  std::size_t offset = 0;  ///< in a point's record
};

/// The header of a PCD file (https://pointclouds.org/documentation/tutorials/pcd_file_format.html),
/// read the way PCL's PCDReader reads it.
struct PcdHeader {
  std::vector<PcdField> fields;
  std::size_t point_step = 0;
  std::uint64_t width = 0, height = 1, points = 0;
  bool has_width = false, has_viewpoint = false;
  std::string data;  ///< ascii, binary or binary_compressed
};

/// PCD's SIZE and TYPE letter (I signed, U unsigned, F floating) as a FieldType.
bool fieldTypeOfPcd(char letter, std::uint64_t size, FieldType& type) {
  static const struct {
    char letter;
    std::uint64_t size;
    FieldType type;
  } kTypes[] = {{'I', 1, FieldType::Int8},    {'U', 1, FieldType::UInt8},   {'I', 2, FieldType::Int16},
                {'U', 2, FieldType::UInt16},  {'I', 4, FieldType::Int32},   {'U', 4, FieldType::UInt32},
                {'I', 8, FieldType::Int64},   {'U', 8, FieldType::UInt64},  {'F', 4, FieldType::Float32},
                {'F', 8, FieldType::Float64}};
  for (const auto& t : kTypes)
    if (t.letter == letter && t.size == size) return type = t.type, true;
  return false;
}

char pcdLetterOf(FieldType type) {
  switch (type) {
    case FieldType::Int8:
    case FieldType::Int16:
    case FieldType::Int32:
    case FieldType::Int64: return 'I';
    case FieldType::UInt8:
    case FieldType::UInt16:
    case FieldType::UInt32:
    case FieldType::UInt64: return 'U';
    case FieldType::Float32:
    case FieldType::Float64: break;
  }
  return 'F';
}

PcdHeader readHeader(FileReader& in) {
  const std::string& path = in.path();
  PcdHeader h;
  std::vector<std::string> names, letters;
  std::vector<std::uint64_t> sizes, counts;
  std::string_view line;
  while (h.data.empty()) {
    if (!in.readLine(line)) throw FileError(path, "header", "no DATA line: not a PCD file, or a truncated one");
    std::istringstream words{std::string(line)};
    std::string key;
    if (!(words >> key) || key[0] == '#') continue;
    const auto numbers = [&](std::vector<std::uint64_t>& out) {
      for (std::string w; words >> w;) {
        double v = 0;
        if (!parseNumber(w, v) || v < 0 || v != std::floor(v))
          throw FileError(path, "header", key + " holds '" + w + "', not a count");
        out.push_back(static_cast<std::uint64_t>(v));
      }
    };
    std::vector<std::uint64_t> one;
    if (key == "FIELDS" || key == "COLUMNS") {
      for (std::string w; words >> w;) names.push_back(w);
    } else if (key == "SIZE") {
      numbers(sizes);
    } else if (key == "TYPE") {
      for (std::string w; words >> w;) letters.push_back(w);
    } else if (key == "COUNT") {
      numbers(counts);
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      numbers(one);
      if (one.size() != 1) throw FileError(path, "header", key + " must hold one count");
      (key == "WIDTH" ? h.width : key == "HEIGHT" ? h.height : h.points) = one[0];
      h.has_width = h.has_width || key == "WIDTH";
    } else if (key == "VIEWPOINT") {
      h.has_viewpoint = true;
    } else if (key == "DATA") {
      words >> h.data;
      if (h.data != "ascii" && h.data != "binary" && h.data != "binary_compressed")
        throw FileError(path, "header", "DATA '" + h.data + "' is not ascii, binary or binary_compressed");
    }
  }
  if (names.empty()) throw FileError(path, "header", "no FIELDS line");
  if (sizes.size() != names.size()) throw FileError(path, "header", "SIZE must give one size per field");
  if (letters.empty()) letters.assign(names.size(), "F");  // PCD 0.5 has no TYPE: floats
  if (counts.empty()) counts.assign(names.size(), 1);
  if (letters.size() != names.size() || counts.size() != names.size())
    throw FileError(path, "header", "TYPE and COUNT must give one entry per field");
  for (std::size_t k = 0; k < names.size(); ++k) {
    PcdField f;
    f.name = names[k];
    if (letters[k].size() != 1 || !fieldTypeOfPcd(letters[k][0], sizes[k], f.type))
      throw FileError(path, "header", "field '" + f.name + "' has TYPE " + letters[k] + " SIZE " +
                                          std::to_string(sizes[k]) + ", which PCD does not define");
    if (counts[k] == 0 || counts[k] > (1u << 20)) throw FileError(path, "header", "field '" + f.name + "' has COUNT 0 or absurd");
    f.count = static_cast<std::uint32_t>(counts[k]);
    f.offset = h.point_step;
    h.point_step += fieldTypeSize(f.type) * f.count;
    h.fields.push_back(f);
  }
  if (!h.has_width) h.width = h.points, h.height = 1;
  if (h.height != 0 && h.width > std::numeric_limits<std::uint64_t>::max() / h.height)
    throw FileError(path, "header", "WIDTH x HEIGHT overflows");
  return h;
}

/// liblzf's format, as PCL's binary_compressed uses it: literal runs and back references.
void lzfDecompress(const std::string& path, const unsigned char* in, std::size_t in_size, std::vector<char>& out) {
  const auto corrupt = [&] { return FileError(path, "data", "the binary_compressed data is corrupt"); };
  std::size_t ip = 0, op = 0;
  while (ip < in_size) {
    const unsigned ctrl = in[ip++];
    if (ctrl < 32) {  // ctrl + 1 literal bytes
      const std::size_t n = ctrl + 1;
      if (ip + n > in_size || op + n > out.size()) throw corrupt();
      std::memcpy(out.data() + op, in + ip, n);
      ip += n, op += n;
    } else {  // a back reference of (ctrl >> 5) + 2 bytes, longer with an extra length byte
      std::size_t n = ctrl >> 5;
      if (n == 7) {
        if (ip >= in_size) throw corrupt();
        n += in[ip++];
      }
      n += 2;
      if (ip >= in_size) throw corrupt();
      const std::size_t back = ((ctrl & 0x1f) << 8) + in[ip++] + 1;
      if (back > op || op + n > out.size()) throw corrupt();
      for (std::size_t k = 0; k < n; ++k, ++op) out[op] = out[op - back];  // may overlap: byte by byte
    }
  }
  if (op != out.size()) throw corrupt();
}

/// The points' records, row after row, whatever the DATA kind.
std::vector<char> readRecords(FileReader& in, const PcdHeader& h, std::uint64_t n) {
  const std::string& path = in.path();
  std::vector<char> records(n * h.point_step);
  if (h.data == "binary") {
    if (!in.read(records.data(), records.size()))
      throw FileError(path, "data", "the file ends before its " + std::to_string(n) + " points");
  } else if (h.data == "binary_compressed") {
    std::uint32_t sizes[2];
    if (!in.read(sizes, sizeof sizes)) throw FileError(path, "data", "no compressed sizes after the header");
    if (sizes[1] != records.size())
      throw FileError(path, "data", "the uncompressed size " + std::to_string(sizes[1]) + " is not the " +
                                        std::to_string(records.size()) + " bytes the header's points need");
    std::vector<unsigned char> packed(sizes[0]);
    if (!in.read(packed.data(), packed.size())) throw FileError(path, "data", "the compressed data is truncated");
    std::vector<char> columns(records.size());
    lzfDecompress(path, packed.data(), packed.size(), columns);
    // Compressed PCD stores each field's values together (all x, then all y...): back to records.
    std::size_t at = 0;
    for (const auto& f : h.fields) {
      const std::size_t bytes = fieldTypeSize(f.type) * f.count;
      for (std::uint64_t i = 0; i < n; ++i, at += bytes)
        std::memcpy(records.data() + i * h.point_step + f.offset, columns.data() + at, bytes);
    }
  } else {
    std::vector<std::string_view> words;
    std::size_t values = 0;
    for (const auto& f : h.fields) values += f.count;
    std::string_view line;
    for (std::uint64_t i = 0; i < n;) {
      if (!in.readLine(line))
        throw FileError(path, "data", "the file ends after " + std::to_string(i) + " of its " + std::to_string(n) + " points");
      splitOnBlanks(line, words);
      if (words.empty()) continue;
      if (words.size() < values)
        throw FileError(path, "line " + std::to_string(in.lineNumber()),
                        std::to_string(words.size()) + " values where the fields need " + std::to_string(values));
      std::size_t w = 0;
      char* rec = records.data() + i * h.point_step;
      for (const auto& f : h.fields)
        for (std::uint32_t k = 0; k < f.count; ++k, ++w) {
          double v = 0;
          if (!parseNumber(words[w], v))
            throw FileError(path, "line " + std::to_string(in.lineNumber()), "'" + std::string(words[w]) + "' is not a number");
          encodeValue(rec + f.offset + k * fieldTypeSize(f.type), v, f.type, false);
        }
      ++i;
    }
  }
  return records;
}

}  // namespace

PointCloud readPcd(const std::string& path, const ReadOptions& options) {
  FileReader in(path);
  const PcdHeader h = readHeader(in);
  const std::uint64_t n = h.width * h.height;
  // A count the file cannot hold is refused before any allocation, so that a corrupt header never
  // allocates gigabytes. Per point: ascii needs at least one character and a separator per value; binary
  // the record size; LZF gains at most about 100x on real data, so 1000x is a safe bound.
  std::uint64_t values = 0;
  for (const auto& f : h.fields) values += f.count;
  const std::uint64_t min_bytes = h.data == "ascii" ? 2 * std::max<std::uint64_t>(values, 1)
                                  : h.data == "binary" ? std::max<std::uint64_t>(h.point_step, 1)
                                                       : 1;
  const std::uint64_t budget = h.data == "binary_compressed" ? in.remaining() * 1000 : in.remaining() + 1;
  if (n > budget / min_bytes)
    throw FileError(path, "header",
                    "POINTS " + std::to_string(n) + " is more than the " + std::to_string(in.remaining()) +
                        " bytes after the header can hold (truncated file or wrong count)");
  const std::vector<char> records = readRecords(in, h, n);

  PointCloud cloud;
  cloud.source.path = path;
  cloud.source.format = "pcd";
  cloud.source.version = h.has_viewpoint ? "0.7" : "0.6";  // VIEWPOINT came with 0.7

  const PcdField* axes[3] = {nullptr, nullptr, nullptr};
  struct Column {
    std::size_t offset;
    FieldType type;
    std::size_t field;
  };
  std::vector<Column> columns;
  struct Colour {
    std::size_t offset;
    bool alpha;
    std::size_t first_field;  // red, then green, blue (and alpha)
  };
  std::vector<Colour> colours;
  for (const auto& f : h.fields) {
    if (f.name == "x" || f.name == "y" || f.name == "z") {
      axes[f.name[0] - 'x'] = &f;
      continue;
    }
    if (f.name == "_") continue;  // PCL's padding
    if ((f.name == "rgb" || f.name == "rgba") && fieldTypeSize(f.type) == 4 && f.count == 1) {
      // PCL packs colour as 0xAARRGGBB in 4 bytes: unpack to the red/green/blue fields of PLY and LAS.
      const bool alpha = f.name == "rgba";
      colours.push_back({f.offset, alpha, cloud.fields.size()});
      for (const char* name : {"red", "green", "blue", "alpha"})
        if (alpha || std::strcmp(name, "alpha") != 0) cloud.fields.push_back(ScalarField{name, FieldType::UInt8, {}});
      continue;
    }
    for (std::uint32_t k = 0; k < f.count; ++k) {
      columns.push_back({f.offset + k * fieldTypeSize(f.type), f.type, cloud.fields.size()});
      cloud.fields.push_back(ScalarField{f.count > 1 ? f.name + "_" + std::to_string(k) : f.name, f.type, {}});
    }
  }
  for (int k = 0; k < 3; ++k)
    if (!axes[k] || axes[k]->count != 1) throw FileError(path, "header", "no numeric x, y and z fields");
  cloud.source.double_coordinates = axes[0]->type == FieldType::Float64;

  CloudBuilder builder(cloud, path, options, "point", n);
  for (auto& f : cloud.fields) f.values.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const char* rec = records.data() + i * h.point_step;
    const Eigen::Vector3d p(decodeValue(rec + axes[0]->offset, axes[0]->type, false),
                            decodeValue(rec + axes[1]->offset, axes[1]->type, false),
                            decodeValue(rec + axes[2]->offset, axes[2]->type, false));
    // Organised clouds mark missing returns with NaN: skipped, and counted, like any invalid point.
    if (!builder.add(p, i)) continue;
    for (const auto& c : colours) {
      std::uint32_t v;
      std::memcpy(&v, rec + c.offset, 4);
      for (std::size_t k = 0; k < (c.alpha ? 4u : 3u); ++k)
        cloud.fields[c.first_field + k].values.push_back((v >> (k == 3 ? 24 : 16 - 8 * k)) & 0xff);
    }
    for (const auto& c : columns) cloud.fields[c.field].values.push_back(decodeValue(rec + c.offset, c.type, false));
  }
  builder.finish();
  return cloud;
}

void writePcd(const std::string& path, const PointCloud& cloud, const WriteOptions& /*options*/) {
  requireFieldSizesMatch(cloud, "writePcd");
  // PCD has no shift: global coordinates in double when a float could not hold them (PCL point types
  // then no longer map x/y/z directly; the file keeps the survey's coordinates, which matters more).
  const bool double_xyz = needsDoubleCoordinates(cloud);
  const FieldType xyz_type = double_xyz ? FieldType::Float64 : FieldType::Float32;

  // 8-bit colour goes out packed as PCL's "rgb"/"rgba", which PointXYZRGB maps; deeper colour (LAS's
  // 16 bits) stays in separate fields rather than lose its low byte.
  const ScalarField* rgb[4] = {cloud.field("red"), cloud.field("green"), cloud.field("blue"), cloud.field("alpha")};
  const bool pack = rgb[0] && rgb[1] && rgb[2] && rgb[0]->type == FieldType::UInt8 &&
                    rgb[1]->type == FieldType::UInt8 && rgb[2]->type == FieldType::UInt8;
  const bool pack_alpha = pack && rgb[3] && rgb[3]->type == FieldType::UInt8;

  // The layout of PCL's PCDWriter::writeBinary: a v0.7 header, then the records.
  std::vector<PcdField> fields;
  std::size_t point_step = 0;
  auto addField = [&](const std::string& name, FieldType type) {
    fields.push_back({name, type, 1, point_step});
    point_step += fieldTypeSize(type);
    return fields.back().offset;
  };
  for (const char* axis : {"x", "y", "z"}) addField(axis, xyz_type);
  // PCL's PointXYZRGB reads "rgb" as a float holding the bytes, PointXYZRGBA "rgba" as an integer.
  const std::size_t colour_offset = pack ? addField(pack_alpha ? "rgba" : "rgb", pack_alpha ? FieldType::UInt32 : FieldType::Float32) : 0;
  std::vector<std::pair<const ScalarField*, std::size_t>> columns;
  for (const auto& f : cloud.fields) {
    if (pack && (&f == rgb[0] || &f == rgb[1] || &f == rgb[2] || (pack_alpha && &f == rgb[3]))) continue;
    columns.emplace_back(&f, addField(singleWordName(f.name), f.type));
  }
  std::ostringstream header;
  header << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS";
  for (const auto& f : fields) header << ' ' << f.name;
  header << "\nSIZE";
  for (const auto& f : fields) header << ' ' << fieldTypeSize(f.type);
  header << "\nTYPE";
  for (const auto& f : fields) header << ' ' << pcdLetterOf(f.type);
  header << "\nCOUNT";
  for (std::size_t k = 0; k < fields.size(); ++k) header << " 1";
  header << "\nWIDTH " << cloud.size() << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << cloud.size()
         << "\nDATA binary\n";

  std::vector<char> records(cloud.size() * point_step);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    char* rec = records.data() + i * point_step;
    const Eigen::Vector3d g = cloud.global(i);
    for (int k = 0; k < 3; ++k) encodeValue(rec + k * fieldTypeSize(xyz_type), g[k], xyz_type, false);
    if (pack) {
      auto byte = [&](const ScalarField* f) {
        const double v = f->values[i];
        return std::isfinite(v) ? static_cast<std::uint32_t>(std::clamp(std::round(v), 0.0, 255.0)) : 0u;
      };
      const std::uint32_t v = (pack_alpha ? byte(rgb[3]) << 24 : 0u) | byte(rgb[0]) << 16 | byte(rgb[1]) << 8 | byte(rgb[2]);
      std::memcpy(rec + colour_offset, &v, 4);
    }
    for (const auto& [f, offset] : columns) encodeValue(rec + offset, f->values[i], f->type, false);
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  const std::string text = header.str();
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.write(records.data(), static_cast<std::streamsize>(records.size()));
  out.close();
  if (!out) throw FileError(path, "", "cannot write the PCD file");
}

}  // namespace volchange
