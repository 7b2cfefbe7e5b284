#pragma once
/// \file
/// The bridge between volchange::PointCloud and pcl::PointCloud<PointT>.
///
/// PCL point types hold float coordinates, so PCL clouds made here hold the *local* coordinates
/// (global = local + PointCloud::shift): the shift stays on the volchange side and must be handed back
/// to fromPcl. Colour, intensity and normals travel with the points when the point type has them.
/// Only code that already works with PCL (filters, registration) should include this header: it pulls
/// in PCL's point types.
///
/// \code
///   volchange::PointCloud cloud = volchange::readCloud("2021-03-01.las");
///   pcl::PointCloud<pcl::PointXYZI> pcl_cloud;
///   volchange::toPcl(cloud, pcl_cloud);             // local coordinates, intensity copied
///   // ... PCL filtering on pcl_cloud ...
///   volchange::PointCloud back;
///   volchange::fromPcl(pcl_cloud, cloud.shift, back);  // same shift: same global coordinates
///   volchange::writeCloud("filtered.ply", back);
/// \endcode

#include <volchange/common/point_cloud.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/type_traits.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace volchange {

namespace pcl_conversion_detail {

/// The first of \p names that \p cloud has, or nullptr: normals are "nx" in PLY (CloudCompare) and
/// "normal_x" in PCD.
inline const ScalarField* firstField(const PointCloud& cloud, std::initializer_list<const char*> names) {
  for (const char* n : names)
    if (const ScalarField* f = cloud.field(n)) return f;
  return nullptr;
}

/// A colour channel as 8 bits: LAS stores 16-bit colour, which is scaled down when any value needs it.
inline std::uint8_t colourByte(double value, bool sixteen_bit) {
  if (!std::isfinite(value)) return 0;
  const double v = sixteen_bit ? value / 257.0 : value;
  return static_cast<std::uint8_t>(std::clamp(std::round(v), 0.0, 255.0));
}

inline bool needsSixteenBit(const ScalarField& f) {
  return std::any_of(f.values.begin(), f.values.end(), [](double v) { return v > 255.0; });
}

}  // namespace pcl_conversion_detail

/// Copies \p in into \p out (resized; width = size, height = 1) in local coordinates. Copies the
/// "intensity" field, "red"/"green"/"blue" (8-bit, or 16-bit scaled to 8) and "nx"/"ny"/"nz" (or
/// "normal_x"...) when PointT has intensity, rgb or normal_x/y/z; fields PointT cannot hold are dropped.
template <typename PointT>
void toPcl(const PointCloud& in, pcl::PointCloud<PointT>& out) {
  namespace d = pcl_conversion_detail;
  out.resize(in.size());
  out.width = static_cast<std::uint32_t>(in.size());
  out.height = 1;
  out.is_dense = true;
  for (std::size_t i = 0; i < in.size(); ++i) {
    out[i].x = in.points[i].x();
    out[i].y = in.points[i].y();
    out[i].z = in.points[i].z();
  }
  if constexpr (pcl::traits::has_intensity_v<PointT>) {
    if (const ScalarField* f = in.field("intensity"))
      for (std::size_t i = 0; i < in.size(); ++i) out[i].intensity = static_cast<float>(f->values[i]);
  }
  if constexpr (pcl::traits::has_color_v<PointT>) {
    const ScalarField* r = in.field("red");
    const ScalarField* g = in.field("green");
    const ScalarField* b = in.field("blue");
    if (r && g && b) {
      const bool wide = d::needsSixteenBit(*r) || d::needsSixteenBit(*g) || d::needsSixteenBit(*b);
      for (std::size_t i = 0; i < in.size(); ++i) {
        out[i].r = d::colourByte(r->values[i], wide);
        out[i].g = d::colourByte(g->values[i], wide);
        out[i].b = d::colourByte(b->values[i], wide);
      }
    }
  }
  if constexpr (pcl::traits::has_normal_v<PointT>) {
    const ScalarField* nx = d::firstField(in, {"nx", "normal_x"});
    const ScalarField* ny = d::firstField(in, {"ny", "normal_y"});
    const ScalarField* nz = d::firstField(in, {"nz", "normal_z"});
    if (nx && ny && nz)
      for (std::size_t i = 0; i < in.size(); ++i) {
        out[i].normal_x = static_cast<float>(nx->values[i]);
        out[i].normal_y = static_cast<float>(ny->values[i]);
        out[i].normal_z = static_cast<float>(nz->values[i]);
      }
  }
}

/// Copies \p in, whose coordinates are local to \p shift, into \p out (replaced): points, the shift, and
/// "intensity" (float32), "red"/"green"/"blue" (uint8) and "nx"/"ny"/"nz" (float32) when PointT has them.
/// Points with a NaN coordinate (PCL's organised clouds) are kept as they are: PCL's own
/// pcl::removeNaNFromPointCloud drops them when that is wanted.
template <typename PointT>
void fromPcl(const pcl::PointCloud<PointT>& in, const Eigen::Vector3d& shift, PointCloud& out) {
  out = PointCloud();
  out.shift = shift;
  out.points.resize(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) out.points[i] = Eigen::Vector3f(in[i].x, in[i].y, in[i].z);
  // Each field is filled before the next is added: addField may move the earlier ones.
  auto copy = [&](const char* name, FieldType type, auto value_of) {
    ScalarField& f = out.addField(name, type);
    for (std::size_t i = 0; i < in.size(); ++i) f.values[i] = value_of(in[i]);
  };
  if constexpr (pcl::traits::has_intensity_v<PointT>)
    copy("intensity", FieldType::Float32, [](const PointT& p) { return p.intensity; });
  if constexpr (pcl::traits::has_color_v<PointT>) {
    copy("red", FieldType::UInt8, [](const PointT& p) { return p.r; });
    copy("green", FieldType::UInt8, [](const PointT& p) { return p.g; });
    copy("blue", FieldType::UInt8, [](const PointT& p) { return p.b; });
  }
  if constexpr (pcl::traits::has_normal_v<PointT>) {
    copy("nx", FieldType::Float32, [](const PointT& p) { return p.normal_x; });
    copy("ny", FieldType::Float32, [](const PointT& p) { return p.normal_y; });
    copy("nz", FieldType::Float32, [](const PointT& p) { return p.normal_z; });
  }
}

// Compiled once in volchange_common for the point types volchange's filters and registration use.
#define VOLCHANGE_PCL_CONVERSION_TYPES(X) \
  X(pcl::PointXYZ) X(pcl::PointXYZI) X(pcl::PointXYZRGB) X(pcl::PointNormal) X(pcl::PointXYZRGBNormal)
#define VOLCHANGE_PCL_CONVERSION_EXTERN(T)                                       \
  extern template void toPcl<T>(const PointCloud&, pcl::PointCloud<T>&);         \
  extern template void fromPcl<T>(const pcl::PointCloud<T>&, const Eigen::Vector3d&, PointCloud&);
VOLCHANGE_PCL_CONVERSION_TYPES(VOLCHANGE_PCL_CONVERSION_EXTERN)
#undef VOLCHANGE_PCL_CONVERSION_EXTERN

}  // namespace volchange
