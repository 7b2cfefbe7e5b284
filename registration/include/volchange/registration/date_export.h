#pragma once
/// \file
/// A registered date's poses as CSV and its tie points as a cloud, in global coordinates (local + shift).
///
/// poses.csv: image,x,y,z,qw,qx,qy,qz,omega,phi,kappa,registered,note. x y z is the camera centre;
/// the quaternion is COLMAP's (world to camera, OpenCV camera axes: x right, y down, z forward);
/// omega phi kappa are the photogrammetric angles in degrees (see omegaPhiKappaDegrees).

#include <volchange/registration/image_block.h>

#include <Eigen/Core>

#include <string>

namespace volchange::registration {

void writePosesCsv(const std::string& path, const ImageBlock& model, const Eigen::Vector3d& shift);

/// Tie points with their colour (red, green, blue) and number of observations, through writeCloud (the
/// format follows the extension; the shift is kept).
void writeTiePoints(const std::string& path, const ImageBlock& model, const Eigen::Vector3d& shift);

}  // namespace volchange::registration
