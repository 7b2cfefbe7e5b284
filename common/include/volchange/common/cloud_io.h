#pragma once
/// \file
/// One interface to read and write clouds whatever the format: PLY, LAS, PCD, XYZ/TXT/CSV.
///
/// \code
///   volchange::ReadOptions opt;                 // automatic shift
///   volchange::PointCloud a = volchange::readCloud("2021-03-01.las", opt);
///   opt.shift = volchange::ShiftPolicy::fixed(a.shift);   // the next date shares a's shift
///   volchange::PointCloud b = volchange::readCloud("2021-04-12.ply", opt);
///   volchange::writeCloud("b.las", b);          // temp file renamed into place
/// \endcode

#include <volchange/common/coordinate_shift.h>
#include <volchange/common/point_cloud.h>

#include <functional>
#include <string>
#include <utility>

namespace volchange {

enum class CloudFormat { Unknown, Ply, Las, Laz, Pcd, Xyz };

/// "ply", "las", "laz", "pcd", "xyz", "unknown".
const char* cloudFormatName(CloudFormat format);

/// Format from the file's first bytes when it exists (magic "ply", "LASF", PCD header), else from
/// the extension (.ply .las .laz .pcd .xyz .txt .csv .asc, any case).
CloudFormat detectFormat(const std::string& path);
/// Format from the extension alone, for outputs.
CloudFormat formatFromExtension(const std::string& path);

struct ReadOptions {
  ShiftPolicy shift;
  /// Points with a NaN or infinite coordinate are skipped (and counted in the warnings) when true;
  /// when false they are an error naming the point.
  bool skip_invalid_points = true;
  /// Called once, on the reading thread, as soon as the shift is chosen (at the first valid point), long
  /// before the read ends: it lets another cloud's read start in the same shift (see readCloudPair).
  std::function<void(const Eigen::Vector3d& shift)> on_shift_chosen;
  /// Threads that decode a compressed (LAZ) file's chunks; <= 0: one per core.
  int threads = 0;
};

struct WriteOptions {
  enum class PlyEncoding { BinaryLittleEndian, BinaryBigEndian, Ascii };
  PlyEncoding ply_encoding = PlyEncoding::BinaryLittleEndian;
  /// LAS coordinate resolution in metres when the cloud did not come from a LAS file (a LAS source
  /// keeps its own scale). 0.1 mm: sub-millimetre round trips and a range of +-214 km about the offset.
  double las_scale = 1.0e-4;
};

/// Reads any supported file. Throws FileError naming the file, where, and what was expected.
PointCloud readCloud(const std::string& path, const ReadOptions& options = {});

/// Reads \p reference_path, and \p target_path in the reference's shift (chosen by \p options.shift), the
/// two on two threads unless \p threads is 1: the target's read starts once the reference's first valid
/// point fixed the shift. The clouds are those of two readCloud calls one after the other; an error of
/// either read is thrown (the reference's first).
std::pair<PointCloud, PointCloud> readCloudPair(const std::string& reference_path, const std::string& target_path,
                                                const ReadOptions& options = {}, int threads = 0);

/// Writes \p cloud in the format of \p path's extension, with global coordinates restored. The data go
/// to a temporary file beside \p path that is renamed over it only when complete.
void writeCloud(const std::string& path, const PointCloud& cloud, const WriteOptions& options = {});

}  // namespace volchange
