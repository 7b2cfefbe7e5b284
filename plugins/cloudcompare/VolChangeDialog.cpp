#include "VolChangeDialog.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>

namespace {

QDoubleSpinBox* metres(double max, int decimals, const QString& zero) {
  auto* box = new QDoubleSpinBox;
  box->setRange(0.0, max);
  box->setDecimals(decimals);
  box->setSpecialValueText(zero);
  box->setSuffix(" m");
  return box;
}

}  // namespace

VolChangeDialog::VolChangeDialog(const QString& reference, const QString& target, QWidget* parent)
    : QDialog(parent), reference_(reference), target_(target) {
  setWindowTitle("Volumetric change (volchange)");
  const volchange::HierarchicalOctreeComparator::Options defaults;
  names_ = new QLabel;
  auto* swap = new QPushButton("Swap dates");
  connect(swap, &QPushButton::clicked, this, [this] {
    swapped_ = !swapped_;
    updateNames();
  });
  updateNames();

  depth_ = new QSpinBox;
  depth_->setRange(0, 15);
  depth_->setSpecialValueText("automatic");
  depth_->setValue(defaults.depth);
  coarse_depth_ = new QSpinBox;
  coarse_depth_->setRange(0, 15);
  coarse_depth_->setSpecialValueText("automatic");
  coarse_depth_->setValue(defaults.coarse_depth);
  leaf_size_ = metres(1000.0, 3, "from the depth");
  subvoxels_ = new QComboBox;
  for (int n : {1, 8, 64}) subvoxels_->addItem(QString::number(n), n);
  subvoxels_->setCurrentIndex(subvoxels_->findData(defaults.subvoxels));
  threshold_ = new QDoubleSpinBox;
  threshold_->setRange(0.0, 1e12);
  threshold_->setDecimals(3);
  threshold_->setSpecialValueText("automatic");
  min_component_ = new QSpinBox;
  min_component_->setRange(1, 100000);
  min_component_->setValue(defaults.min_component);
  grid_size_ = metres(1000.0, 3, "from the voxels");

  auto* form = new QFormLayout;
  form->addRow(names_, swap);
  form->addRow("Finest depth", depth_);
  form->addRow("Coarse depth", coarse_depth_);
  form->addRow("Leaf size (overrides depth)", leaf_size_);
  form->addRow("Sub-voxels per node", subvoxels_);
  form->addRow("Change threshold (1/m^6)", threshold_);
  form->addRow("Smallest component (voxels)", min_component_);
  form->addRow("Volume grid size", grid_size_);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(form);
  layout->addWidget(buttons);
}

void VolChangeDialog::updateNames() {
  names_->setText(QString("Reference (earlier): %1\nTarget (later): %2")
                      .arg(swapped_ ? target_ : reference_, swapped_ ? reference_ : target_));
}

qvolchange::Parameters VolChangeDialog::parameters() const {
  qvolchange::Parameters p;
  p.detection.depth = depth_->value();
  p.detection.coarse_depth = coarse_depth_->value();
  p.detection.leaf_size = leaf_size_->value();
  p.detection.subvoxels = subvoxels_->currentData().toInt();
  p.detection.threshold = threshold_->value();
  p.detection.min_component = min_component_->value();
  p.volume.grid_size = grid_size_->value();
  return p;
}
