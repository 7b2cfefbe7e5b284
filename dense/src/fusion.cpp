#include "fusion.h"

#include <volchange/common/parallel_for.h>

#include <cmath>

namespace volchange::dense {
namespace {

// One fused point before it goes into the cloud, and the source pixels it consumed.
struct Fused {
  Eigen::Vector3d position;
  Eigen::Vector3f normal;
  std::array<std::uint8_t, 3> colour;
  int views = 0;
  bool valid = false;
  std::vector<std::pair<int, std::size_t>> consumed;  // (view, pixel)
};

}  // namespace

FusionResult fuseDepthMaps(const std::vector<DenseView>& views, const std::vector<ViewNeighbourhood>& neighbours,
                           const std::vector<bool>& used, LruCache<DepthMap>& depth_maps, const DensifyOptions& options,
                           const ProgressCallback& progress, const std::string& stage) {
  FusionResult result;
  result.consistent_pixels.assign(views.size(), 0);
  // A pixel already merged into a point of an earlier reference makes no second point.
  std::vector<std::vector<bool>> consumed(views.size());
  for (std::size_t v = 0; v < views.size(); ++v)
    if (used[v]) consumed[v].assign(static_cast<std::size_t>(views[v].width) * views[v].height, false);
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Vector3f> normals;
  std::vector<std::array<std::uint8_t, 3>> colours;
  std::vector<int> counts;
  const double max_err2 = options.max_reprojection_error_px * options.max_reprojection_error_px;
  int refs_done = 0, refs_total = 0;
  for (std::size_t v = 0; v < views.size(); ++v) refs_total += used[v] ? 1 : 0;

  for (std::size_t r = 0; r < views.size(); ++r) {
    if (!used[r]) continue;
    const DenseView& ref = views[r];
    const auto ref_map = depth_maps.get(static_cast<int>(r));
    std::vector<std::shared_ptr<const DepthMap>> src_maps;
    std::vector<int> src_ids;
    for (int s : neighbours[r].sources)
      if (used[static_cast<std::size_t>(s)]) {
        src_ids.push_back(s);
        src_maps.push_back(depth_maps.get(s));
      }
    const cv::Mat colour = ref.loadColour();
    const Eigen::Matrix3d Rt = ref.R.transpose();
    std::vector<std::vector<Fused>> rows(static_cast<std::size_t>(ref.height));
    parallelFor(static_cast<std::size_t>(ref.height), 8, options.threads, [&](std::size_t begin, std::size_t end) {
      for (std::size_t yy = begin; yy < end; ++yy) {
        const int y = static_cast<int>(yy);
        auto& out = rows[yy];
        for (int x = 0; x < ref.width; ++x) {
          const std::size_t i = static_cast<std::size_t>(y) * ref.width + x;
          const float d = ref_map->depth[i];
          if (d <= 0.0f || consumed[r][i]) continue;
          const Eigen::Vector3d X = ref.backproject(x, y, d);
          Fused f;
          Eigen::Vector3d sum = X;
          f.views = 1;
          for (std::size_t k = 0; k < src_ids.size(); ++k) {
            const DenseView& src = views[static_cast<std::size_t>(src_ids[k])];
            const Eigen::Vector3d Xs = src.toCamera(X);
            if (Xs.z() <= 0.0) continue;
            const Eigen::Vector2d uv = src.projectCamera(Xs);
            const int qx = static_cast<int>(std::lround(uv.x())), qy = static_cast<int>(std::lround(uv.y()));
            if (qx < 0 || qy < 0 || qx >= src.width || qy >= src.height) continue;
            const std::size_t q = static_cast<std::size_t>(qy) * src.width + qx;
            const float ds = src_maps[k]->depth[q];
            if (ds <= 0.0f) continue;
            if (std::abs(Xs.z() - ds) > options.max_relative_depth_difference * ds) continue;
            const Eigen::Vector3d Xback = src.backproject(qx, qy, ds);
            const Eigen::Vector3d Xr = ref.toCamera(Xback);
            if (Xr.z() <= 0.0) continue;
            if ((ref.projectCamera(Xr) - Eigen::Vector2d(x, y)).squaredNorm() > max_err2) continue;
            sum += Xback;
            ++f.views;
            f.consumed.emplace_back(src_ids[k], q);
          }
          if (f.views < options.min_views) continue;
          f.valid = true;
          f.position = sum / f.views;
          const Eigen::Vector3d nc(ref_map->normal[3 * i], ref_map->normal[3 * i + 1], ref_map->normal[3 * i + 2]);
          f.normal = (Rt * nc).cast<float>();
          const cv::Vec3b bgr = colour.at<cv::Vec3b>(y, x);
          f.colour = {bgr[2], bgr[1], bgr[0]};
          out.push_back(std::move(f));
        }
      }
    });
    // In pixel order, whatever the threads: a source pixel consumed here makes no point of its own later.
    for (auto& row : rows)
      for (auto& f : row) {
        ++result.consistent_pixels[r];
        for (const auto& c : f.consumed) consumed[static_cast<std::size_t>(c.first)][c.second] = true;
        positions.push_back(f.position);
        normals.push_back(f.normal);
        colours.push_back(f.colour);
        counts.push_back(f.views);
      }
    reportProgress(progress, stage, static_cast<double>(++refs_done) / refs_total);
  }

  PointCloud& cloud = result.cloud;
  const std::size_t n = positions.size();
  cloud.points.resize(n);
  for (std::size_t i = 0; i < n; ++i) cloud.points[i] = positions[i].cast<float>();
  const char* normal_names[3] = {"nx", "ny", "nz"};
  for (int k = 0; k < 3; ++k) {
    auto& field = cloud.addField(normal_names[k], FieldType::Float32);
    for (std::size_t i = 0; i < n; ++i) field.values[i] = normals[i][k];
  }
  const char* colour_names[3] = {"red", "green", "blue"};
  for (int k = 0; k < 3; ++k) {
    auto& field = cloud.addField(colour_names[k], FieldType::UInt8);
    for (std::size_t i = 0; i < n; ++i) field.values[i] = colours[i][static_cast<std::size_t>(k)];
  }
  auto& views_field = cloud.addField("scalar_views", FieldType::UInt16);
  for (std::size_t i = 0; i < n; ++i) views_field.values[i] = counts[i];
  return result;
}

}  // namespace volchange::dense
