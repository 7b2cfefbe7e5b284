#pragma once
// The parameters of the menu action; every field at 0 leaves the choice to the data, as the CLI does.

#include "CloudBridge.h"

#include <QDialog>

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QSpinBox;

class VolChangeDialog : public QDialog {
  Q_OBJECT
 public:
  VolChangeDialog(const QString& reference, const QString& target, QWidget* parent = nullptr);
  qvolchange::Parameters parameters() const;
  /// Swaps which cloud is the reference (the earlier date).
  bool swapped() const { return swapped_; }

 private:
  void updateNames();
  QString reference_, target_;
  bool swapped_ = false;
  QLabel* names_;
  QSpinBox* depth_;
  QSpinBox* coarse_depth_;
  QDoubleSpinBox* leaf_size_;
  QComboBox* subvoxels_;
  QDoubleSpinBox* threshold_;
  QSpinBox* min_component_;
  QDoubleSpinBox* grid_size_;
};
