#include <volchange/common/pcd_io.h>

#include <volchange/common/error.h>

#include "binary_values.h"
#include "cloud_builder.h"
#include "file_reader.h"
#include "writer_support.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

namespace volchange {

namespace {

/// PCL reports its failures on the console; volchange reports them as a FileError instead.
class QuietPcl {
 public:
  QuietPcl() : previous_(pcl::console::getVerbosityLevel()) { pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS); }
  ~QuietPcl() { pcl::console::setVerbosityLevel(previous_); }
  QuietPcl(const QuietPcl&) = delete;
  QuietPcl& operator=(const QuietPcl&) = delete;

 private:
  pcl::console::VERBOSITY_LEVEL previous_;
};

bool fieldTypeOfPcl(std::uint8_t datatype, FieldType& type) {
  switch (datatype) {
    case pcl::PCLPointField::INT8: type = FieldType::Int8; return true;
    case pcl::PCLPointField::UINT8: type = FieldType::UInt8; return true;
    case pcl::PCLPointField::INT16: type = FieldType::Int16; return true;
    case pcl::PCLPointField::UINT16: type = FieldType::UInt16; return true;
    case pcl::PCLPointField::INT32: type = FieldType::Int32; return true;
    case pcl::PCLPointField::UINT32: type = FieldType::UInt32; return true;
    case pcl::PCLPointField::INT64: type = FieldType::Int64; return true;
    case pcl::PCLPointField::UINT64: type = FieldType::UInt64; return true;
    case pcl::PCLPointField::FLOAT32: type = FieldType::Float32; return true;
    case pcl::PCLPointField::FLOAT64: type = FieldType::Float64; return true;
    default: return false;
  }
}

std::uint8_t pclTypeOf(FieldType type) {
  switch (type) {
    case FieldType::Int8: return pcl::PCLPointField::INT8;
    case FieldType::UInt8: return pcl::PCLPointField::UINT8;
    case FieldType::Int16: return pcl::PCLPointField::INT16;
    case FieldType::UInt16: return pcl::PCLPointField::UINT16;
    case FieldType::Int32: return pcl::PCLPointField::INT32;
    case FieldType::UInt32: return pcl::PCLPointField::UINT32;
    case FieldType::Int64: return pcl::PCLPointField::INT64;
    case FieldType::UInt64: return pcl::PCLPointField::UINT64;
    case FieldType::Float32: return pcl::PCLPointField::FLOAT32;
    case FieldType::Float64: break;
  }
  return pcl::PCLPointField::FLOAT64;
}

/// PCL sizes its buffer from the header's POINTS before reading any data: a count the file cannot hold
/// is refused here first, so that a corrupt header never makes it allocate gigabytes.
void checkHeaderCountFitsFile(const std::string& path) {
  FileReader in(path);
  std::string_view line;
  std::uint64_t points = 0, point_bytes = 0, values = 0;
  std::string data;
  while (data.empty() && in.readLine(line)) {
    std::istringstream s{std::string(line)};
    std::string key;
    s >> key;
    if (key == "POINTS") {
      s >> points;
    } else if (key == "SIZE" || key == "COUNT") {
      // SIZE * COUNT summed over fields is the record size; COUNT alone gives the ascii token count.
      std::vector<std::uint64_t> v;
      for (std::uint64_t x; s >> x;) v.push_back(x);
      if (key == "SIZE") {
        for (auto x : v) point_bytes += x;
      } else {
        values = 0;
        for (auto x : v) values += x;
      }
    } else if (key == "DATA") {
      s >> data;
    }
  }
  if (data.empty()) throw FileError(path, "header", "no DATA line: not a PCD file, or a truncated one");
  // Per point: ascii needs at least one character and a separator per value; binary the record size; LZF
  // compression gains at most about 100x on real data, so 1000x is a safe bound.
  const std::uint64_t min_bytes = data == "ascii" ? 2 * std::max<std::uint64_t>(values, 1)
                                  : data == "binary" ? std::max<std::uint64_t>(point_bytes, 1)
                                                     : 1;
  const std::uint64_t budget = data == "binary_compressed" ? in.remaining() * 1000 : in.remaining() + 1;
  if (points > budget / min_bytes)
    throw FileError(path, "header",
                    "POINTS " + std::to_string(points) + " is more than the " + std::to_string(in.remaining()) +
                        " bytes after the header can hold (truncated file or wrong count)");
}

}  // namespace

PointCloud readPcd(const std::string& path, const ReadOptions& options) {
  checkHeaderCountFitsFile(path);
  pcl::PCLPointCloud2 blob;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0;
  {
    QuietPcl quiet;
    pcl::PCDReader reader;
    if (reader.read(path, blob, origin, orientation, version) < 0)
      throw FileError(path, "", "PCL cannot read it as PCD (malformed header, truncated or corrupt data)");
  }
  PointCloud cloud;
  cloud.source.path = path;
  cloud.source.format = "pcd";
  cloud.source.version = version == pcl::PCDReader::PCD_V6 ? "0.6" : "0.7";

  const pcl::PCLPointField* axes[3] = {nullptr, nullptr, nullptr};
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
  for (const auto& f : blob.fields) {
    if (f.name == "x" || f.name == "y" || f.name == "z") {
      axes[f.name[0] - 'x'] = &f;
      continue;
    }
    if (f.name == "_") continue;  // PCL's padding
    FieldType type;
    if (!fieldTypeOfPcl(f.datatype, type))
      throw FileError(path, "header", "field '" + f.name + "' has a type PCL does not define");
    if ((f.name == "rgb" || f.name == "rgba") && fieldTypeSize(type) == 4 && f.count == 1) {
      // PCL packs colour as 0xAARRGGBB in 4 bytes: unpack to the red/green/blue fields of PLY and LAS.
      const bool alpha = f.name == "rgba";
      colours.push_back({f.offset, alpha, cloud.fields.size()});
      for (const char* n : {"red", "green", "blue", "alpha"})
        if (alpha || std::strcmp(n, "alpha") != 0) cloud.fields.push_back(ScalarField{n, FieldType::UInt8, {}});
      continue;
    }
    for (std::uint32_t k = 0; k < std::max<std::uint32_t>(f.count, 1); ++k) {
      columns.push_back({f.offset + k * fieldTypeSize(type), type, cloud.fields.size()});
      cloud.fields.push_back(ScalarField{f.count > 1 ? f.name + "_" + std::to_string(k) : f.name, type, {}});
    }
  }
  FieldType axis_type[3];
  for (int k = 0; k < 3; ++k)
    if (!axes[k] || !fieldTypeOfPcl(axes[k]->datatype, axis_type[k]))
      throw FileError(path, "header", "no numeric x, y and z fields");
  cloud.source.double_coordinates = axis_type[0] == FieldType::Float64;

  const std::size_t n = static_cast<std::size_t>(blob.width) * blob.height;
  if (blob.data.size() < n * blob.point_step)
    throw FileError(path, "", "PCL returned fewer bytes than the header's points need");
  CloudBuilder builder(cloud, path, options, "point", n);
  for (auto& f : cloud.fields) f.values.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const char* rec = reinterpret_cast<const char*>(blob.data.data()) + i * blob.point_step;
    const Eigen::Vector3d p(decodeValue(rec + axes[0]->offset, axis_type[0], false),
                            decodeValue(rec + axes[1]->offset, axis_type[1], false),
                            decodeValue(rec + axes[2]->offset, axis_type[2], false));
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

  pcl::PCLPointCloud2 blob;
  auto addField = [&](const std::string& name, std::uint8_t datatype, std::size_t size) {
    pcl::PCLPointField f;
    f.name = name;
    f.offset = blob.point_step;
    f.datatype = datatype;
    f.count = 1;
    blob.fields.push_back(f);
    blob.point_step += static_cast<std::uint32_t>(size);
  };
  for (const char* axis : {"x", "y", "z"}) addField(axis, pclTypeOf(xyz_type), fieldTypeSize(xyz_type));
  std::size_t colour_offset = 0;
  if (pack) {
    colour_offset = blob.point_step;
    addField(pack_alpha ? "rgba" : "rgb", pack_alpha ? pcl::PCLPointField::UINT32 : pcl::PCLPointField::FLOAT32, 4);
  }
  std::vector<std::pair<const ScalarField*, std::size_t>> columns;
  for (const auto& f : cloud.fields) {
    if (pack && (&f == rgb[0] || &f == rgb[1] || &f == rgb[2] || (pack_alpha && &f == rgb[3]))) continue;
    columns.emplace_back(&f, blob.point_step);
    addField(singleWordName(f.name), pclTypeOf(f.type), fieldTypeSize(f.type));
  }
  blob.width = static_cast<std::uint32_t>(cloud.size());
  blob.height = 1;
  blob.is_dense = true;
  blob.row_step = blob.point_step * blob.width;
  blob.data.resize(static_cast<std::size_t>(blob.row_step));
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    char* rec = reinterpret_cast<char*>(blob.data.data()) + i * blob.point_step;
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
  QuietPcl quiet;
  pcl::PCDWriter writer;
  if (writer.writeBinary(path, blob) < 0) throw FileError(path, "", "PCL could not write the PCD file");
}

}  // namespace volchange
