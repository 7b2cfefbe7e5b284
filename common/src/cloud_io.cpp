#include <volchange/common/cloud_io.h>

#include <volchange/common/atomic_file.h>
#include <volchange/common/error.h>
#include <volchange/common/las_io.h>
#include <volchange/common/parallel_for.h>
#include <volchange/common/pcd_io.h>
#include <volchange/common/ply_io.h>
#include <volchange/common/xyz_io.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <fstream>
#include <future>

namespace volchange {

const char* cloudFormatName(CloudFormat format) {
  switch (format) {
    case CloudFormat::Ply: return "ply";
    case CloudFormat::Las: return "las";
    case CloudFormat::Laz: return "laz";
    case CloudFormat::Pcd: return "pcd";
    case CloudFormat::Xyz: return "xyz";
    case CloudFormat::Unknown: break;
  }
  return "unknown";
}

namespace {
std::string lowerExtension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  const auto slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}
}  // namespace

CloudFormat formatFromExtension(const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (ext == "ply") return CloudFormat::Ply;
  if (ext == "las") return CloudFormat::Las;
  if (ext == "laz") return CloudFormat::Laz;
  if (ext == "pcd") return CloudFormat::Pcd;
  if (ext == "xyz" || ext == "txt" || ext == "csv" || ext == "asc" || ext == "pts") return CloudFormat::Xyz;
  return CloudFormat::Unknown;
}

CloudFormat detectFormat(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (in) {
    char head[64] = {};
    in.read(head, sizeof head);
    const auto n = static_cast<std::size_t>(in.gcount());
    const std::string s(head, n);
    if (s.rfind("ply", 0) == 0 && n > 3 && (s[3] == '\n' || s[3] == '\r')) return CloudFormat::Ply;
    if (s.rfind("LASF", 0) == 0)
      // LAZ is LAS with a compressed point record: bit 7 (or 6) of the point format byte is set.
      return formatFromExtension(path) == CloudFormat::Laz ? CloudFormat::Laz : CloudFormat::Las;
    if (s.rfind("# .PCD", 0) == 0 || s.rfind("VERSION", 0) == 0) return CloudFormat::Pcd;
  }
  return formatFromExtension(path);
}

PointCloud readCloud(const std::string& path, const ReadOptions& options) {
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw FileError(path, "", std::string("cannot open: ") + std::strerror(errno));
  }
  switch (detectFormat(path)) {
    case CloudFormat::Ply: return readPly(path, options);
    case CloudFormat::Las: return readLas(path, options);
    case CloudFormat::Laz: return readLas(path, options);  // the header says whether the points are compressed
    case CloudFormat::Pcd: return readPcd(path, options);
    case CloudFormat::Xyz: return readXyz(path, options);
    case CloudFormat::Unknown: break;
  }
  throw FileError(path, "", "unknown point-cloud format: expected .ply, .las, .laz, .pcd, .xyz, .txt, .csv or .asc");
}

std::pair<PointCloud, PointCloud> readCloudPair(const std::string& reference_path, const std::string& target_path,
                                                const ReadOptions& options, int threads) {
  if (resolveThreads(threads) == 1) {
    PointCloud reference = readCloud(reference_path, options);
    ReadOptions same_shift = options;
    same_shift.shift = ShiftPolicy::fixed(reference.shift);
    return {std::move(reference), readCloud(target_path, same_shift)};
  }
  // The promise is kept whatever happens to the reference's read (a shift, its final shift when it held no
  // valid point, or its error), so the target's thread never waits for ever.
  std::promise<Eigen::Vector3d> shift_promise;
  std::future<Eigen::Vector3d> shift = shift_promise.get_future();
  bool shift_given = false;
  ReadOptions reference_options = options;
  reference_options.on_shift_chosen = [&](const Eigen::Vector3d& s) {
    if (options.on_shift_chosen) options.on_shift_chosen(s);
    shift_promise.set_value(s);
    shift_given = true;
  };
  std::future<PointCloud> target = std::async(std::launch::async, [&] {
    ReadOptions same_shift = options;
    same_shift.on_shift_chosen = nullptr;
    same_shift.shift = ShiftPolicy::fixed(shift.get());
    return readCloud(target_path, same_shift);
  });
  PointCloud reference;
  try {
    reference = readCloud(reference_path, reference_options);
  } catch (...) {
    if (!shift_given) shift_promise.set_exception(std::current_exception());
    target.wait();
    throw;
  }
  if (!shift_given) shift_promise.set_value(reference.shift);
  return {std::move(reference), target.get()};
}

void writeCloud(const std::string& path, const PointCloud& cloud, const WriteOptions& options) {
  switch (formatFromExtension(path)) {
    case CloudFormat::Ply:
      writeFileAtomically(path, [&](std::ostream& out) { writePly(out, cloud, options); });
      return;
    case CloudFormat::Las:
      writeFileAtomically(path, [&](std::ostream& out) { writeLas(out, cloud, options); });
      return;
    case CloudFormat::Laz:
      writeFileAtomically(path, [&](std::ostream& out) { writeLaz(out, cloud, options); });
      return;
    case CloudFormat::Pcd: {
      AtomicFile file(path);
      writePcd(file.tempPath(), cloud, options);
      file.commit();
      return;
    }
    case CloudFormat::Xyz: {
      const char sep = lowerExtension(path) == "csv" ? ',' : ' ';
      writeFileAtomically(path, [&](std::ostream& out) { writeXyz(out, cloud, sep); });
      return;
    }
    case CloudFormat::Unknown: break;
  }
  throw FileError(path, "", "cannot tell the output format from the extension: use .ply, .las, .laz, .pcd, .xyz, .txt or .csv");
}

}  // namespace volchange
