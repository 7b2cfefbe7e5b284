#include <volchange/registration/date_export.h>

#include <volchange/common/atomic_file.h>
#include <volchange/common/cloud_io.h>

#include <Eigen/Geometry>

#include <cmath>
#include <iomanip>

namespace volchange::registration {

void writePosesCsv(const std::string& path, const ImageBlock& model, const Eigen::Vector3d& shift) {
  writeFileAtomically(path, [&](std::ostream& out) {
    out << "image,x,y,z,qw,qx,qy,qz,omega,phi,kappa,registered,note\n" << std::setprecision(15);
    for (const auto& im : model.images) {
      out << im.name;
      if (im.registered) {
        const Eigen::Vector3d c = im.pose.centre() + shift;
        const Eigen::Quaterniond q(im.pose.rotation());
        const Eigen::Vector3d opk = omegaPhiKappaDegrees(im.pose.rotation());
        out << "," << c.x() << "," << c.y() << "," << c.z() << "," << q.w() << "," << q.x() << "," << q.y() << ","
            << q.z() << "," << opk.x() << "," << opk.y() << "," << opk.z() << ",1,";
      } else {
        out << ",,,,,,,,,,,0,";
      }
      std::string note = im.note;
      for (char& ch : note)
        if (ch == '"') ch = '\'';
      out << (note.empty() ? "" : "\"" + note + "\"") << "\n";
    }
  });
}

void writeTiePoints(const std::string& path, const ImageBlock& model, const Eigen::Vector3d& shift) {
  PointCloud cloud;
  cloud.shift = shift;
  cloud.addField("red", FieldType::UInt8);
  cloud.addField("green", FieldType::UInt8);
  cloud.addField("blue", FieldType::UInt8);
  cloud.addField("observations", FieldType::UInt16);
  // References taken once every field exists: adding a field may move the others.
  auto& red = *cloud.field("red");
  auto& green = *cloud.field("green");
  auto& blue = *cloud.field("blue");
  auto& count = *cloud.field("observations");
  for (const auto& p : model.points) {
    if (!p.triangulated) continue;
    double rgb[3] = {0, 0, 0};
    int n = 0;
    for (const auto& o : p.observations) {
      if (!model.images[o.image].registered) continue;
      const auto& c = model.images[o.image].features.colors[o.feature];
      for (int k = 0; k < 3; ++k) rgb[k] += c[k];
      ++n;
    }
    if (n == 0) continue;
    cloud.points.push_back(p.position.cast<float>());
    red.values.push_back(std::round(rgb[0] / n));
    green.values.push_back(std::round(rgb[1] / n));
    blue.values.push_back(std::round(rgb[2] / n));
    count.values.push_back(n);
  }
  writeCloud(path, cloud);
}

}  // namespace volchange::registration
