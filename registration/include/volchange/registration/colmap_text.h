#pragma once
/// \file
/// COLMAP's text model (cameras.txt, images.txt, points3D.txt), so that COLMAP, OpenMVS and the others
/// can take a registered date from there, and a COLMAP model can be the fixed reference of the next date.
/// Coordinates are written global (the block's local frame + \p shift) at full double precision;
/// pixel coordinates follow COLMAP's convention (0.5, 0.5 is the centre of the first pixel) at the
/// images' original size.
///
/// \code
///   volchange::registration::writeColmapText("out/d2/sparse", reg.date(1), shift);
///   ImageBlock ref = volchange::registration::readColmapText("colmap/sparse/0", "images/", shift);
/// \endcode

#include <volchange/registration/image_block.h>

#include <Eigen/Core>

#include <string>

namespace volchange::registration {

/// Writes the registered images of \p model (camera model FULL_OPENCV) and its tie points. Creates
/// \p folder; each file is written atomically.
void writeColmapText(const std::string& folder, const ImageBlock& model, const Eigen::Vector3d& shift);

/// Reads cameras.txt and images.txt of \p folder (SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL, RADIAL, OPENCV,
/// FULL_OPENCV with k4..k6 zero). Image paths are \p images_folder / NAME; coordinates have \p shift
/// subtracted. Every image read is registered. Throws FileError naming the line on anything else.
ImageBlock readColmapText(const std::string& folder, const std::string& images_folder, const Eigen::Vector3d& shift);

}  // namespace volchange::registration
