#include "idv/plugin/RenderingPanel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QSlider>

#include "idv/views/SliceImage.h"

namespace idv::plugin {
namespace {

template <typename T>
int indexOf(const std::vector<std::pair<std::string, T>>& choices, T value) {
  for (std::size_t i = 0; i < choices.size(); ++i) {
    if (choices[i].second == value) {
      return static_cast<int>(i);
    }
  }
  return 0;
}

template <typename T>
void fill(QComboBox* box, const std::vector<std::pair<std::string, T>>& choices) {
  for (const auto& c : choices) {
    box->addItem(QString::fromStdString(c.first));
  }
}

}  // namespace

RenderingPanel::RenderingPanel(QWidget* parent) : QWidget(parent) {
  setObjectName("renderingPanel");
  auto* form = new QFormLayout(this);
  mode_ = new QComboBox(this);
  mode_->setObjectName("compositingMode");
  fill(mode_, compositingChoices());
  slope_ = new QDoubleSpinBox(this);
  slope_->setObjectName("cutoutSlope");
  slope_->setRange(0.05, 20.0);
  slope_->setSingleStep(0.25);
  slope_->setDecimals(2);
  sparseness_ = new QComboBox(this);
  sparseness_->setObjectName("sparseness");
  fill(sparseness_, sparsenessChoices());
  style_ = new QComboBox(this);
  style_->setObjectName("contextStyle");
  fill(style_, styleChoices());
  halo_ = new QCheckBox(tr("halo around the focus"), this);
  halo_->setObjectName("halo");
  shaded_ = new QCheckBox(tr("shading"), this);
  shaded_->setObjectName("shaded");
  preset_ = new QComboBox(this);
  preset_->setObjectName("contextPreset");
  preset_->addItem(tr("(by modality)"));
  form->addRow(tr("Compositing"), mode_);
  balanceStatus_ = new QLabel(this);
  balanceStatus_->setObjectName("vpimcStatus");
  balanceStatus_->setWordWrap(true);
  balanceStatus_->hide();
  form->addRow(balanceStatus_);
  form->addRow(tr("Cut-out slope"), slope_);
  form->addRow(tr("Sparseness"), sparseness_);
  form->addRow(tr("Context style"), style_);
  form->addRow(tr("Context colours"), preset_);
  form->addRow(halo_);
  form->addRow(shaded_);
  window_ = new QComboBox(this);
  window_->setObjectName("sliceWindow");
  setModality("CT");
  maskOpacity_ = new QSlider(Qt::Horizontal, this);
  maskOpacity_->setObjectName("maskOpacity");
  maskOpacity_->setRange(0, 100);
  maskOpacity_->setValue(40);
  probabilityOpacity_ = new QSlider(Qt::Horizontal, this);
  probabilityOpacity_->setObjectName("probabilityOpacity");
  probabilityOpacity_->setRange(0, 100);
  probabilityOpacity_->setValue(50);
  form->addRow(tr("Slice window"), window_);
  // Thin slabs: 10 mm MIP by default, the way lungs are searched for nodules.
  slabOn_ = new QCheckBox(tr("Slab (key S in a view)"), this);
  slabOn_->setObjectName("slabOn");
  slabMm_ = new QDoubleSpinBox(this);
  slabMm_->setObjectName("slabThickness");
  slabMm_->setRange(1.0, 50.0);
  slabMm_->setSuffix(tr(" mm"));
  slabMm_->setValue(10.0);
  slabMode_ = new QComboBox(this);
  slabMode_->setObjectName("slabMode");
  slabMode_->addItem(tr("MIP"), static_cast<int>(views::SlabMode::Mip));
  slabMode_->addItem(tr("MinIP"), static_cast<int>(views::SlabMode::MinIp));
  slabMode_->addItem(tr("Mean"), static_cast<int>(views::SlabMode::Mean));
  form->addRow(slabOn_);
  form->addRow(tr("Slab thickness"), slabMm_);
  form->addRow(tr("Slab mode"), slabMode_);
  const auto slab = [this] {
    emit slabChanged(slabOn_->isChecked(),
                     views::Slab{slabMm_->value(),
                                 static_cast<views::SlabMode>(slabMode_->currentData().toInt())});
  };
  connect(slabOn_, &QCheckBox::toggled, this, slab);
  connect(slabMm_, &QDoubleSpinBox::valueChanged, this, slab);
  connect(slabMode_, &QComboBox::currentIndexChanged, this, slab);
  form->addRow(tr("Mask overlay"), maskOpacity_);
  form->addRow(tr("Probability overlay"), probabilityOpacity_);
  connect(window_, &QComboBox::currentIndexChanged, this, [this](int i) {
    if (!quiet_ && i >= 0) {
      emit sliceWindowChanged(window_->itemData(i).toInt());
    }
  });
  auto overlay = [this] {
    emit overlayChanged(maskOpacity_->value() / 100.0, probabilityOpacity_->value() / 100.0);
  };
  connect(maskOpacity_, &QSlider::valueChanged, this, overlay);
  connect(probabilityOpacity_, &QSlider::valueChanged, this, overlay);
  setSettings(RenderSettings{});
  connect(mode_, &QComboBox::currentIndexChanged, this, &RenderingPanel::emitChange);
  connect(slope_, &QDoubleSpinBox::valueChanged, this, &RenderingPanel::emitChange);
  connect(sparseness_, &QComboBox::currentIndexChanged, this, &RenderingPanel::emitChange);
  connect(style_, &QComboBox::currentIndexChanged, this, &RenderingPanel::emitChange);
  connect(preset_, &QComboBox::currentIndexChanged, this, &RenderingPanel::emitChange);
  connect(halo_, &QCheckBox::toggled, this, &RenderingPanel::emitChange);
  connect(shaded_, &QCheckBox::toggled, this, &RenderingPanel::emitChange);
}

RenderSettings RenderingPanel::settings() const {
  RenderSettings s;
  s.compositing = compositingChoices()[static_cast<std::size_t>(mode_->currentIndex())].second;
  s.cutout_slope = slope_->value();
  s.sparseness = sparsenessChoices()[static_cast<std::size_t>(sparseness_->currentIndex())].second;
  s.context_style = styleChoices()[static_cast<std::size_t>(style_->currentIndex())].second;
  s.halo = halo_->isChecked();
  s.shaded = shaded_->isChecked();
  s.context_preset =
      preset_->currentIndex() <= 0 ? std::string() : preset_->currentText().toStdString();
  return s;
}

void RenderingPanel::setSettings(const RenderSettings& s) {
  quiet_ = true;
  mode_->setCurrentIndex(indexOf(compositingChoices(), s.compositing));
  slope_->setValue(s.cutout_slope);
  sparseness_->setCurrentIndex(indexOf(sparsenessChoices(), s.sparseness));
  style_->setCurrentIndex(indexOf(styleChoices(), s.context_style));
  halo_->setChecked(s.halo);
  shaded_->setChecked(s.shaded);
  const int p = preset_->findText(QString::fromStdString(s.context_preset));
  preset_->setCurrentIndex(std::max(p, 0));
  quiet_ = false;
}

void RenderingPanel::setPresets(const QStringList& presets) {
  quiet_ = true;
  while (preset_->count() > 1) {
    preset_->removeItem(1);
  }
  preset_->addItems(presets);
  quiet_ = false;
}

void RenderingPanel::setModality(const QString& modality) {
  quiet_ = true;
  window_->clear();
  if (modality == "CT") {
    int n = 0;
    for (const views::WindowLevel& w : views::ctWindowPresets()) {
      window_->addItem(
          QStringLiteral("%1 %2/%3").arg(QString::fromStdString(w.name)).arg(w.width).arg(w.center),
          n++);
    }
  } else {
    window_->addItem(tr("1st-99th percentile"), -1);
  }
  quiet_ = false;
}

void RenderingPanel::emitChange() {
  if (!quiet_) {
    emit settingsChanged(settings());
  }
}

void RenderingPanel::setBalanceStatus(const QString& text) {
  balanceStatus_->setText(text);
  balanceStatus_->setVisible(!text.isEmpty());
}

}  // namespace idv::plugin
