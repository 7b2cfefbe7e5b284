#include "VolChangeCommand.h"

#include "CloudBridge.h"

#include <volchange/common/error.h>

#include <ccPointCloud.h>

#include <functional>
#include <map>

namespace {

constexpr char kKeyword[] = "VOLCHANGE";

// Each sub-option reads its value into the parameters; the table is the documentation of the command.
using Setter = std::function<bool(qvolchange::Parameters&, const QString&)>;

Setter integer(int volchange::HierarchicalOctreeComparator::Options::*member) {
  return [member](qvolchange::Parameters& p, const QString& text) {
    bool ok = false;
    p.detection.*member = text.toInt(&ok);
    return ok;
  };
}

Setter number(double volchange::HierarchicalOctreeComparator::Options::*member) {
  return [member](qvolchange::Parameters& p, const QString& text) {
    bool ok = false;
    p.detection.*member = text.toDouble(&ok);
    return ok;
  };
}

const std::map<QString, Setter>& subOptions() {
  using O = volchange::HierarchicalOctreeComparator::Options;
  static const std::map<QString, Setter> options{
      {"DEPTH", integer(&O::depth)},
      {"COARSE_DEPTH", integer(&O::coarse_depth)},
      {"SUBVOXELS", integer(&O::subvoxels)},
      {"MIN_COMPONENT", integer(&O::min_component)},
      {"LEAF_SIZE", number(&O::leaf_size)},
      {"THRESHOLD", number(&O::threshold)},
      {"SURFACE_DISTANCE", number(&O::surface_distance)},
      {"PLANE_DISTANCE", number(&O::plane_distance)},
      {"MAX_HOLE_SIZE", number(&O::max_hole_size)},
      {"GRID_SIZE",
       [](qvolchange::Parameters& p, const QString& text) {
         bool ok = false;
         p.volume.grid_size = text.toDouble(&ok);
         return ok;
       }},
  };
  return options;
}

}  // namespace

VolChangeCommand::VolChangeCommand() : Command("Volumetric change (volchange)", kKeyword) {}

bool VolChangeCommand::process(ccCommandLineInterface& cmd) {
  cmd.print("[VOLCHANGE] volumetric change between the first two loaded clouds");
  qvolchange::Parameters parameters;
  while (!cmd.arguments().empty()) {
    const QString token = cmd.arguments().front();
    if (!token.startsWith("-")) break;
    const auto option = subOptions().find(token.mid(1).toUpper());
    if (option == subOptions().end()) break;  // the next CloudCompare command
    cmd.arguments().pop_front();
    if (cmd.arguments().empty()) return cmd.error(QString("Missing value after %1").arg(token));
    const QString value = cmd.arguments().takeFirst();
    if (!option->second(parameters, value)) return cmd.error(QString("Invalid value '%1' after %2").arg(value, token));
  }
  if (cmd.clouds().size() < 2)
    return cmd.error(QString("-%1 needs two loaded clouds (reference, then target), got %2")
                         .arg(kKeyword)
                         .arg(cmd.clouds().size()));
  CLCloudDesc& reference = cmd.clouds()[0];
  CLCloudDesc& target = cmd.clouds()[1];
  qvolchange::Outcome outcome;
  try {
    outcome = qvolchange::compareClouds(*reference.pc, *target.pc, parameters);
  } catch (const std::exception& e) {
    return cmd.error(QString("[VOLCHANGE] %1").arg(e.what()));
  }
  cmd.print(QString::fromStdString(outcome.detection.BriefReport()));
  cmd.print(qvolchange::volumeLine(outcome));

  CLCloudDesc voxels(outcome.voxel_cloud, reference.basename + "_CHANGED_VOXELS", reference.path);
  cmd.clouds().push_back(voxels);
  if (cmd.autoSaveMode()) {
    for (CLCloudDesc* desc : {&cmd.clouds()[0], &cmd.clouds()[1], &cmd.clouds().back()}) {
      const QString error = cmd.exportEntity(*desc, "VOLCHANGE");
      if (!error.isEmpty()) return cmd.error(error);
    }
  }
  return true;
}
