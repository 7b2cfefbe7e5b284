#pragma once
/// \file
/// volchange's own cloud: float coordinates relative to a double shift, plus named scalar fields.
///
/// Survey coordinates (UTM: x ~ 5e5, y ~ 5e6) do not fit a float to the millimetre, so points are
/// held relative to a per-dataset shift, as CloudCompare does: global = local + shift. The shift is
/// kept exactly and restored by every writer. This header is deliberately free of PCL.

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace volchange {

/// Storage type of a scalar field in its source file, kept so that a round trip writes it back alike.
enum class FieldType : std::uint8_t { Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float32, Float64 };

/// "int8", "uint8", ... "float32", "float64".
const char* fieldTypeName(FieldType type);
/// Size in bytes of one value.
std::size_t fieldTypeSize(FieldType type);

/// One value per point. Values are held as double whatever the type, so any integer up to 2^53 and
/// any float survives exactly.
struct ScalarField {
  std::string name;
  FieldType type = FieldType::Float32;
  std::vector<double> values;
};

/// Axis-aligned bounds in global (shifted back) coordinates.
struct Bounds {
  Eigen::Vector3d min = Eigen::Vector3d::Constant(0.0);
  Eigen::Vector3d max = Eigen::Vector3d::Constant(0.0);
  bool empty = true;
  void extend(const Eigen::Vector3d& p);
};

struct LasLayout;  // volchange/common/las_io.h: what a LAS file said about itself, for LAS -> LAS.

/// What the file a cloud came from said about itself. Informational; writers may reuse it.
struct SourceInfo {
  std::string path;
  std::string format;                 ///< "ply", "las", "pcd", "xyz"
  std::string version;                ///< e.g. "1.4" (LAS), "binary_little_endian 1.0" (PLY)
  bool double_coordinates = false;    ///< the file stored x, y, z as double (or scaled integers)
  std::vector<std::string> warnings;  ///< what the reader skipped or repaired, one sentence each
  std::shared_ptr<const LasLayout> las;
};

/// A point cloud: points[i] + shift is point i in the file's coordinates.
class PointCloud {
 public:
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3f> points;
  std::vector<ScalarField> fields;
  SourceInfo source;

  std::size_t size() const { return points.size(); }
  bool empty() const { return points.empty(); }

  /// Point i in the file's (global) coordinates, in double.
  Eigen::Vector3d global(std::size_t i) const { return points[i].cast<double>() + shift; }

  /// The field of that name, or nullptr.
  ScalarField* field(const std::string& name);
  const ScalarField* field(const std::string& name) const;
  /// Adds (or replaces) a field with size() zero values and returns it.
  ScalarField& addField(const std::string& name, FieldType type);

  /// Re-expresses every point relative to \p new_shift (computed in double).
  void setShift(const Eigen::Vector3d& new_shift);

  /// Bounds in global coordinates; empty for an empty cloud.
  Bounds bounds() const;

  /// Keeps only the points at \p indices (in that order), fields alike.
  PointCloud subset(const std::vector<std::size_t>& indices) const;
};

}  // namespace volchange
