#pragma once
/// \file
/// What the dense matcher is measured by on real images with true cameras (the Strecha sets): the block of
/// true cameras it densifies, the distances between two clouds, how flat and how complete a painted planar
/// object comes out, and which points of one date the object hides from the other date's cameras.
///
/// \code
///   auto block = volchange::dense_checks::trueBlock(set, halves[0]);
///   auto d = volchange::dense_checks::nearestDistances(even_points, odd_points);
///   double median_gsd = volchange::dense_checks::median(d) / gsd;
/// \endcode

#include <strecha/strecha_set.h>

#include <volchange/dense/densify.h>
#include <volchange/registration/image_block.h>

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace volchange::dense_checks {

/// \p images of \p set as a registered block: their true cameras at the original size (one focal length,
/// the mean of fx and fy: 0.2% apart, under 0.35 px at a 800 px working size), no tie point; image paths
/// \p image_dir / NAME (the set's own images when empty).
registration::ImageBlock trueBlock(const strecha::StrechaSet& set, const std::vector<std::string>& images,
                                   const std::string& image_dir = "");

/// For each point of \p from, the distance to the nearest point of \p to (CloudCompare's C2C).
std::vector<double> nearestDistances(const std::vector<Eigen::Vector3d>& from, const std::vector<Eigen::Vector3d>& to);

/// The median (0 for none); \p values is reordered.
double median(std::vector<double> values);

/// The cameras of \p images.
std::vector<strecha::TrueCamera> camerasOf(const strecha::StrechaSet& set, const std::vector<std::string>& images);

/// The ground sampling distance on \p face: the median over \p cameras that see its centre of the centre's
/// depth over the focal length at a working size of \p max_image_size (0: original).
double gsdOnFace(const strecha::PlanarFace& face, const std::vector<strecha::TrueCamera>& cameras, int max_image_size);

struct FaceCheck {
  std::size_t points = 0;         ///< cloud points over the face (inside its rectangle, within the band)
  double median_distance = 0.0;   ///< of those points to its plane
  std::size_t samples = 0;        ///< grid samples of the face seen by at least min_views cameras
  double coverage = 0.0;          ///< fraction of those with a cloud point within the cover distance
};

/// The points of \p cloud within \p band of \p face's plane and over its rectangle, and the face sampled
/// every \p step (samples the object hides from fewer than \p min_views of \p cameras left out: they cannot
/// be matched), a sample covered when a cloud point is within \p cover_distance of it.
FaceCheck checkFace(const std::vector<Eigen::Vector3d>& cloud, const strecha::PlanarFace& face, double band,
                    double step, double cover_distance, const std::vector<strecha::TrueCamera>& cameras,
                    int min_views);

/// Per point of \p cloud: 1 when at least \p min_views of \p cameras frame it but fewer than \p min_views
/// see it past \p object: a surface that date could match without the object and cannot with it (the
/// dense matcher keeps a point that \p min_views views agree on).
std::vector<std::uint8_t> hiddenByObject(const std::vector<Eigen::Vector3d>& cloud, const strecha::PlanarObject& object,
                                         const std::vector<strecha::TrueCamera>& cameras, int min_views);

/// The rotation taking the cameras' up (against the mean of their image-down axes: photographs are taken
/// upright) to +z: the frame the comparator expects of survey clouds (its free-space evidence looks along
/// vertical columns), where a Strecha set's own frame has no vertical axis.
Eigen::Matrix3d uprightRotation(const std::vector<strecha::TrueCamera>& cameras);

/// The three checks of a Strecha set with its true cameras (bench_densify_strecha prints them, the test
/// asserts them on a short case).
struct StrechaDenseOptions {
  int max_image_size = 800;  ///< the dense matching's working size
  int threads = 2;
  double coverage = 0.2;        ///< of the odd images' area the wall covers (their median)
  double depth_fraction = 0.5;  ///< of the way from the cameras to the scene, where the wall stands
  unsigned seed = 1;            ///< the wall's texture
  bool halves = true;           ///< densify the odd images without the wall too, and compare the halves
  bool change = true;           ///< densify the even images and run the change check (false: only the wall)
  bool wall = true;             ///< paint the wall and check it (false: the halves alone; no change check)
  /// The matcher's other options (its max_image_size and threads are the two above).
  dense::DensifyOptions densify;
};

struct StrechaDenseReport {
  std::string set;
  std::size_t even_images = 0, odd_images = 0;
  std::vector<std::string> densify_reports;  ///< each densify's output and BriefReport
  /// 1. Halves: the mean of the two densify summaries' median GSD, and the median nearest-neighbour distance
  /// each way between the even and the odd cloud (0 when not run).
  double gsd = 0.0, even_to_odd_m = 0.0, odd_to_even_m = 0.0;
  /// 2. The wall painted into the odd images: its size, the images it is seen in and the mean fraction of
  /// their pixels, the GSD on it, and checkFace(band 10 GSD, step 1 GSD, covered within 2 GSD, 3 views).
  double wall_width = 0.0, wall_height = 0.0, wall_pixel_fraction = 0.0, wall_gsd = 0.0;
  std::size_t wall_images = 0;
  FaceCheck wall;
  /// 3. comparePair(even, odd with the wall), both turned upright (uprightRotation), default options: the odd
  /// points on the wall and those flagged changed; the even points the wall hides from the odd images
  /// (hiddenByObject, 3 views), and the other even points, with those flagged changed.
  std::size_t on_wall = 0, on_wall_changed = 0, hidden = 0, hidden_changed = 0, other = 0, other_changed = 0;
  /// comparePair(even, odd) without the wall (when the halves are run), the same way: the points of each
  /// half, and those flagged changed (false change: nothing changed).
  std::size_t halves_even = 0, halves_even_changed = 0, halves_odd = 0, halves_odd_changed = 0;
  std::string detection_report, volume_report;
  double seconds = 0.0;
};

/// Densifies the even and the odd images of the set in \p set_dir from their true cameras (depth maps kept
/// in \p work, reused by a later call with the same options), paints the wall into the odd images and
/// densifies them again, and measures the three checks. Throws on missing data or I/O errors.
StrechaDenseReport measureStrechaSet(const std::string& set_dir, const std::string& work,
                                     const StrechaDenseOptions& options);

/// The machine's load average over the last minute (-1 when unknown): said beside every timing.
double loadAverage();

}  // namespace volchange::dense_checks
