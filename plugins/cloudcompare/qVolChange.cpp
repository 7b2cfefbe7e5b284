#include "qVolChange.h"

#include "CloudBridge.h"
#include "VolChangeCommand.h"
#include "VolChangeDialog.h"

#include <ccHObjectCaster.h>
#include <ccPointCloud.h>

#include <QAction>
#include <QApplication>
#include <QCursor>
#include <QMainWindow>

namespace {

std::vector<ccPointCloud*> selectedClouds(const ccHObject::Container& selected) {
  std::vector<ccPointCloud*> clouds;
  for (ccHObject* e : selected)
    if (e->isA(CC_TYPES::POINT_CLOUD)) clouds.push_back(ccHObjectCaster::ToPointCloud(e));
  return clouds;
}

}  // namespace

qVolChange::qVolChange(QObject* parent)
    : QObject(parent), ccStdPluginInterface(":/CC/plugin/qVolChange/info.json") {}

void qVolChange::onNewSelection(const ccHObject::Container& selected) {
  if (action_) action_->setEnabled(selectedClouds(selected).size() == 2);
}

QList<QAction*> qVolChange::getActions() {
  if (!action_) {
    action_ = new QAction("Volumetric change (two clouds)", this);
    action_->setToolTip(getDescription());
    action_->setIcon(getIcon());
    connect(action_, &QAction::triggered, this, &qVolChange::compareSelected);
  }
  return {action_};
}

void qVolChange::registerCommands(ccCommandLineInterface* cmd) {
  cmd->registerCommand(ccCommandLineInterface::Command::Shared(new VolChangeCommand));
}

void qVolChange::compareSelected() {
  if (!m_app) return;
  std::vector<ccPointCloud*> clouds = selectedClouds(m_app->getSelectedEntities());
  if (clouds.size() != 2) {
    m_app->dispToConsole("[qVolChange] select exactly two point clouds (reference, then target)",
                         ccMainAppInterface::ERR_CONSOLE_MESSAGE);
    return;
  }
  VolChangeDialog dialog(clouds[0]->getName(), clouds[1]->getName(), m_app->getMainWindow());
  if (!dialog.exec()) return;
  if (dialog.swapped()) std::swap(clouds[0], clouds[1]);

  QApplication::setOverrideCursor(Qt::WaitCursor);
  try {
    qvolchange::Outcome outcome = qvolchange::compareClouds(*clouds[0], *clouds[1], dialog.parameters());
    QApplication::restoreOverrideCursor();
    for (const std::string& line : {outcome.detection.BriefReport(), outcome.volume.BriefReport()})
      m_app->dispToConsole(QString("[qVolChange] %1").arg(QString::fromStdString(line)));
    m_app->dispToConsole(qvolchange::volumeLine(outcome), ccMainAppInterface::STD_CONSOLE_MESSAGE);
    outcome.voxel_cloud->setDisplay(clouds[0]->getDisplay());
    m_app->addToDB(outcome.voxel_cloud);
  } catch (const std::exception& e) {
    QApplication::restoreOverrideCursor();
    m_app->dispToConsole(QString("[qVolChange] %1").arg(e.what()), ccMainAppInterface::ERR_CONSOLE_MESSAGE);
  }
  m_app->refreshAll();
  m_app->updateUI();
}
