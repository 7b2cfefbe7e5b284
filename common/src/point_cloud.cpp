#include <volchange/common/point_cloud.h>

#include <volchange/common/error.h>

namespace volchange {

const char* fieldTypeName(FieldType type) {
  switch (type) {
    case FieldType::Int8: return "int8";
    case FieldType::UInt8: return "uint8";
    case FieldType::Int16: return "int16";
    case FieldType::UInt16: return "uint16";
    case FieldType::Int32: return "int32";
    case FieldType::UInt32: return "uint32";
    case FieldType::Int64: return "int64";
    case FieldType::UInt64: return "uint64";
    case FieldType::Float32: return "float32";
    case FieldType::Float64: return "float64";
  }
  return "unknown";
}

std::size_t fieldTypeSize(FieldType type) {
  switch (type) {
    case FieldType::Int8:
    case FieldType::UInt8: return 1;
    case FieldType::Int16:
    case FieldType::UInt16: return 2;
    case FieldType::Int32:
    case FieldType::UInt32:
    case FieldType::Float32: return 4;
    case FieldType::Int64:
    case FieldType::UInt64:
    case FieldType::Float64: return 8;
  }
  return 0;
}

void Bounds::extend(const Eigen::Vector3d& p) {
  if (empty) {
    min = max = p;
    empty = false;
  } else {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
}

ScalarField* PointCloud::field(const std::string& name) {
  for (auto& f : fields)
    if (f.name == name) return &f;
  return nullptr;
}

const ScalarField* PointCloud::field(const std::string& name) const {
  for (const auto& f : fields)
    if (f.name == name) return &f;
  return nullptr;
}

ScalarField& PointCloud::addField(const std::string& name, FieldType type) {
  ScalarField* existing = field(name);
  ScalarField& f = existing ? *existing : fields.emplace_back();
  f.name = name;
  f.type = type;
  f.values.assign(points.size(), 0.0);
  return f;
}

void PointCloud::setShift(const Eigen::Vector3d& new_shift) {
  const Eigen::Vector3d delta = shift - new_shift;
  for (auto& p : points) p = (p.cast<double>() + delta).cast<float>();
  shift = new_shift;
}

Bounds PointCloud::bounds() const {
  Bounds b;
  if (points.empty()) return b;
  Eigen::Vector3f lo = points.front(), hi = points.front();
  for (const auto& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  b.extend(lo.cast<double>() + shift);
  b.extend(hi.cast<double>() + shift);
  return b;
}

PointCloud PointCloud::subset(const std::vector<std::size_t>& indices) const {
  PointCloud out;
  out.shift = shift;
  out.source = source;
  out.points.reserve(indices.size());
  for (std::size_t i : indices) {
    if (i >= points.size()) throw Error("PointCloud::subset: index " + std::to_string(i) + " out of range");
    out.points.push_back(points[i]);
  }
  for (const auto& f : fields) {
    ScalarField g{f.name, f.type, {}};
    g.values.reserve(indices.size());
    for (std::size_t i : indices) g.values.push_back(f.values[i]);
    out.fields.push_back(std::move(g));
  }
  return out;
}

}  // namespace volchange
