#include <volchange/plugins/cloud_exchange.h>

#include <volchange/common/error.h>

#include <set>

namespace volchange::plugins {

static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "points must be packed x,y,z floats");
static_assert(static_cast<int>(FieldType::Float64) == VC_FIELD_FLOAT64, "vc_field_type mirrors FieldType");

CloudView::CloudView(const PointCloud& cloud, std::string port_name) : name_(std::move(port_name)) {
  fields_.reserve(cloud.fields.size());
  for (const ScalarField& f : cloud.fields) {
    fields_.push_back({f.name.c_str(), static_cast<vc_field_type>(f.type), const_cast<double*>(f.values.data())});
  }
  view_.name = name_.c_str();
  view_.size = cloud.size();
  view_.xyz = cloud.points.empty() ? nullptr : const_cast<float*>(cloud.points.front().data());
  for (int k = 0; k < 3; ++k) view_.shift[k] = cloud.shift[k];
  view_.fields = fields_.data();
  view_.field_count = fields_.size();
}

PointCloud toPointCloud(const vc_cloud& cloud, const std::string& what) {
  if (cloud.size > 0 && !cloud.xyz) throw Error(what + ": " + std::to_string(cloud.size) + " points but no coordinates");
  if (cloud.field_count > 0 && !cloud.fields) throw Error(what + ": fields announced but missing");
  PointCloud out;
  out.shift = Eigen::Vector3d(cloud.shift[0], cloud.shift[1], cloud.shift[2]);
  out.points.resize(cloud.size);
  for (std::size_t i = 0; i < cloud.size; ++i) {
    out.points[i] = Eigen::Vector3f(cloud.xyz[3 * i], cloud.xyz[3 * i + 1], cloud.xyz[3 * i + 2]);
  }
  std::set<std::string> seen;
  for (std::size_t k = 0; k < cloud.field_count; ++k) {
    const vc_scalar_field& f = cloud.fields[k];
    if (!f.name || !*f.name) throw Error(what + ": field " + std::to_string(k) + " has no name");
    if (!seen.insert(f.name).second) throw Error(what + ": field '" + std::string(f.name) + "' appears twice");
    if (cloud.size > 0 && !f.values) throw Error(what + ": field '" + std::string(f.name) + "' has no values");
    const bool known_type = f.type >= VC_FIELD_INT8 && f.type <= VC_FIELD_FLOAT64;
    ScalarField& field = out.addField(f.name, known_type ? static_cast<FieldType>(f.type) : FieldType::Float64);
    field.values.assign(f.values, f.values + cloud.size);
  }
  return out;
}

}  // namespace volchange::plugins
