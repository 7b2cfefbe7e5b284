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

/// Per point of \p cloud: 1 when at least one of \p cameras has it in frame and every camera that has it in
/// frame sees \p object in front of it (the point is hidden from those cameras' date); 0 otherwise.
std::vector<std::uint8_t> hiddenByObject(const std::vector<Eigen::Vector3d>& cloud, const strecha::PlanarObject& object,
                                         const std::vector<strecha::TrueCamera>& cameras);

/// The machine's load average over the last minute (-1 when unknown): said beside every timing.
double loadAverage();

}  // namespace volchange::dense_checks
