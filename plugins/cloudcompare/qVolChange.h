#pragma once
// qVolChange: volchange's volumetric change detection as a CloudCompare 2.11 standard plugin.

#include <ccStdPluginInterface.h>

class qVolChange : public QObject, public ccStdPluginInterface {
  Q_OBJECT
  Q_INTERFACES(ccStdPluginInterface)
  Q_PLUGIN_METADATA(IID "edf.rd.CloudCompare.ccStdPluginInterface/1.4" FILE "info.json")

 public:
  explicit qVolChange(QObject* parent = nullptr);
  ~qVolChange() override = default;

  void onNewSelection(const ccHObject::Container& selected) override;
  QList<QAction*> getActions() override;
  void registerCommands(ccCommandLineInterface* cmd) override;

 private:
  void compareSelected();
  QAction* action_ = nullptr;
};
