#include "series_pipeline.h"

#include "series_render.h"

#include <volchange/common/cloud_io.h>
#include <volchange/common/error.h>
#include <volchange/common/geotiff.h>
#include <volchange/registration/alignment_report.h>
#include <volchange/registration/change_robust_alignment.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>

namespace fs = std::filesystem;

namespace volchange::cli {

namespace {

/// The series' finest leaf from its pairs' automatic ones: the lower median, so that one pair's odd level does
/// not move the series and a tie goes to the finer (sharper) leaf.
double seriesLeafSize(const std::vector<IntervalVolume>& volumes) {
  std::vector<double> leaves;
  for (const auto& v : volumes) leaves.push_back(v.leaf_size_m);
  std::sort(leaves.begin(), leaves.end());
  return leaves[(leaves.size() - 1) / 2];
}

/// Leaves of one depth level differ only by their pairs' bounding cubes; a level apart they differ by 2.
bool onSameDepthLevel(double a, double b) { return std::max(a, b) <= std::sqrt(2.0) * std::min(a, b); }

/// A folder inside the output folder where the outputs are written before they are moved into place; removed
/// with what it holds unless publish() moved it all out.
class StagingFolder {
 public:
  explicit StagingFolder(const fs::path& outdir) : outdir_(outdir), path_(outdir / ".series-partial") {
    std::error_code ec;
    fs::remove_all(path_, ec);  // left by a run that was killed
    fs::create_directories(path_, ec);
    if (ec) throw FileError(path_.string(), "", "cannot create the staging folder: " + ec.message());
  }
  ~StagingFolder() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  StagingFolder(const StagingFolder&) = delete;
  StagingFolder& operator=(const StagingFolder&) = delete;
  const fs::path& path() const { return path_; }
  /// Moves every entry into the output folder, over an earlier run's entry of the same name.
  void publish() const {
    for (const auto& e : fs::directory_iterator(path_)) {
      const fs::path to = outdir_ / e.path().filename();
      std::error_code ec;
      fs::remove_all(to, ec);
      fs::rename(e.path(), to, ec);
      if (ec) throw FileError(to.string(), "", "cannot move the result into place: " + ec.message());
    }
  }

 private:
  fs::path outdir_, path_;
};

}  // namespace

std::vector<IntervalVolume> runSeriesPipeline(const std::vector<SurveyEntry>& entries, const SeriesSettings& settings,
                                              const std::string& outdir_name) {
  const PairChangeOptions& detect = settings.detect;
  const std::string& extension = settings.cloud_extension;
  const bool verbose = settings.verbose;
  const std::string prefix = "volchange " + settings.command + ": ";
  loadGeoTiffWriterInBackground();  // GDAL's libraries load while the clouds are read and compared
  std::error_code ec;
  fs::create_directories(outdir_name, ec);
  if (ec) throw FileError(outdir_name, "", "cannot create the output folder: " + ec.message());
  const StagingFolder staging(outdir_name);
  const fs::path& outdir = staging.path();

  auto read = [&](const SurveyEntry& e, const ReadOptions& o) {
    PointCloud c = readCloud(e.path, o);
    for (const auto& w : c.source.warnings) std::cerr << prefix << "warning: " << e.path << ": " << w << "\n";
    if (c.empty()) throw FileError(e.path, "", "the cloud of " + e.date + " holds no points");
    return c;
  };
  PointCloud reference = read(entries[0], ReadOptions{});
  ReadOptions same_shift;
  same_shift.shift = ShiftPolicy::fixed(reference.shift);
  const Eigen::Vector3d series_shift = reference.shift;
  const bool align = settings.align;
  const PointCloud first = align ? reference : PointCloud{};
  const auto transformPath = [&](const SurveyEntry& e) { return outdir / "alignment" / (e.date + ".transform.json"); };
  const auto alignToFirst = [&](const SurveyEntry& e, PointCloud cloud) {
    if (!align) return cloud;
    registration::AlignmentOptions alignment;
    alignment.progress = detect.detection.progress;
    const registration::AlignmentResult result = registration::alignToReference(first, cloud, alignment);
    if (verbose) std::cerr << prefix << e.date << " aligned: " << result.BriefReport() << "\n";
    fs::create_directories(outdir / "alignment");
    registration::writeTransformJson(transformPath(e).string(), result);
    return registration::applyAlignment(cloud, result);
  };

  // One interval as `volchange detect` measures it: its folder, its row, its change points.
  std::vector<IntervalVolume> volumes(entries.size() - 1);
  std::vector<PointCloud> interval_changes(entries.size() - 1);
  std::vector<std::string> labels;
  const auto measure = [&](std::size_t i, const PointCloud& from_cloud, const PointCloud& to_cloud,
                           const PairChangeOptions& options) {
    const SurveyEntry &from = entries[i - 1], &to = entries[i];
    const PairChange r = detectPair(from_cloud, to_cloud, options, (outdir / (from.date + "_" + to.date)).string(),
                                    from.path, to.path, std::chrono::steady_clock::now(), extension);
    if (verbose) std::cerr << r.detection.BriefReport() << "\n" << r.volume.BriefReport() << "\n";
    IntervalVolume& v = volumes[i - 1];
    v.from = from.date;
    v.to = to.date;
    v.days = to.day - from.day;
    v.removed_m3 = r.volume.removed_m3;
    v.added_m3 = r.volume.added_m3;
    v.removed_m3_per_day = v.removed_m3 / v.days;
    v.leaf_size_m = r.detection.leaf_size;
    v.removed = r.volume.removed_interval;
    v.added = r.volume.added_interval;
    PointCloud& changes = interval_changes[i - 1];
    changes = PointCloud{};
    appendChanges(changes, from_cloud, r.reference_changed, static_cast<int>(i), -1);
    appendChanges(changes, to_cloud, r.target_changed, static_cast<int>(i), +1);
  };
  for (std::size_t i = 1; i < entries.size(); ++i) {
    if (verbose) std::cerr << prefix << entries[i - 1].date << " -> " << entries[i].date << "\n";
    PointCloud target = alignToFirst(entries[i], read(entries[i], same_shift));
    measure(i, reference, target, detect);
    labels.push_back(entries[i - 1].date + " -> " + entries[i].date);
    reference = std::move(target);
  }
  reference = PointCloud{};

  // Automatic depths are chosen pair by pair and can land a level apart when the point density sits near
  // the detector's bar: such intervals (and the rate per day) would not be comparable. The pairs off the
  // series' level are measured again at its leaf, re-read from their paths so that two clouds are held.
  double series_leaf = detect.detection.leaf_size;
  if (detect.detection.depth == 0 && detect.detection.leaf_size == 0.0) {
    series_leaf = seriesLeafSize(volumes);
    PairChangeOptions at_series_leaf = detect;
    at_series_leaf.detection.leaf_size = series_leaf;
    const auto readDate = [&](std::size_t k) {
      PointCloud c = read(entries[k], same_shift);
      if (!align || k == 0) return c;
      return registration::applyTransform(c, registration::readTransformJson(transformPath(entries[k]).string()),
                                          series_shift);
    };
    for (std::size_t i = 1; i < entries.size(); ++i) {
      const double own_leaf = volumes[i - 1].leaf_size_m;
      if (onSameDepthLevel(own_leaf, series_leaf)) continue;
      if (verbose)
        std::cerr << prefix << labels[i - 1] << " measured again at the series' " << series_leaf
                  << " m leaf (its own: " << own_leaf << " m)\n";
      measure(i, readDate(i - 1), readDate(i), at_series_leaf);
    }
  }
  double cumulative = 0.0;
  std::vector<VolumeInterval> removed_so_far;
  PointCloud changes;
  for (std::size_t i = 0; i < volumes.size(); ++i) {
    cumulative += volumes[i].removed_m3;
    volumes[i].cumulative_removed_m3 = cumulative;
    removed_so_far.push_back(volumes[i].removed);
    volumes[i].cumulative_removed = VolumeInterval::sum(removed_so_far);
    appendChangePoints(changes, interval_changes[i]);
  }
  writeVolumesCsv((outdir / "volumes.csv").string(), volumes);
  writeVolumesJson((outdir / "volumes.json").string(), volumes, series_leaf);
  writeVolumesSvg((outdir / "volumes.svg").string(), volumes);
  writeCloud((outdir / ("changes_by_date." + extension)).string(), changes);
  renderChanges(changes, labels, (outdir / "changes_top.png").string(), (outdir / "changes_oblique.png").string());
  staging.publish();
  return volumes;
}

}  // namespace volchange::cli
