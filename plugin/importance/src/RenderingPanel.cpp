#include "idv/plugin/RenderingPanel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSlider>
#include <QTableWidget>
#include <QToolButton>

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

/// Halo colours offered (RGB in [0, 1]).
const std::vector<std::pair<std::string, std::array<double, 3>>>& haloColours() {
  static const std::vector<std::pair<std::string, std::array<double, 3>>> colours = {
      {"green", {0.2, 1.0, 0.3}},
      {"yellow", {1.0, 0.9, 0.2}},
      {"cyan", {0.2, 0.9, 1.0}},
      {"white", {1.0, 1.0, 1.0}},
      {"magenta", {1.0, 0.3, 0.9}}};
  return colours;
}

QDoubleSpinBox* spin(QWidget* parent, const char* name, double lo, double hi, double step,
                     int decimals, const QString& suffix = {}) {
  auto* b = new QDoubleSpinBox(parent);
  b->setObjectName(name);
  b->setRange(lo, hi);
  b->setSingleStep(step);
  b->setDecimals(decimals);
  b->setSuffix(suffix);
  return b;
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
  labels_ = new QCheckBox(tr("labels"), this);
  labels_->setObjectName("labels");
  labels_->setToolTip(tr("Label each focus object (id, long axis, probability) in the 3D view"));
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
  {
    auto* row = new QHBoxLayout;  // one row: the panel keeps its height
    row->addWidget(halo_);
    row->addWidget(labels_);
    row->addStretch(1);
    form->addRow(row);
  }
  // Folded away by default: importances, halo, quality and the context style's parameters.
  auto* toggle = new QToolButton(this);
  toggle->setObjectName("detailToggle");
  toggle->setText(tr("Importance and detail"));
  toggle->setCheckable(true);
  toggle->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
  toggle->setArrowType(Qt::RightArrow);
  toggle->setAutoRaise(true);
  toggle->setMaximumHeight(shaded_->sizeHint().height());
  form->addRow(shaded_, toggle);  // one row: the panel's first layout keeps its height
  detail_ = new QWidget(this);
  detail_->setObjectName("detailBox");
  auto* more = new QFormLayout(detail_);
  more->setContentsMargins(0, 0, 0, 0);
  focusImportance_ = spin(detail_, "focusImportance", 0.1, 10.0, 0.25, 2, tr(" x"));
  more->addRow(tr("Focus importance"), focusImportance_);
  const char* bandNames[3] = {"bandNearImportance", "bandMiddleImportance", "bandRestImportance"};
  const QString bandLabels[3] = {tr("Context within 10 mm"), tr("Context within 30 mm"),
                                 tr("Rest of the chest")};
  for (int b = 0; b < 3; ++b) {
    bandImportance_[b] = spin(detail_, bandNames[b], 0.0, 10.0, 0.05, 2);
    more->addRow(bandLabels[b], bandImportance_[b]);
  }
  contextImportance_ = spin(detail_, "contextImportance", 0.0, 10.0, 0.05, 2);
  more->addRow(tr("Context (no findings)"), contextImportance_);
  haloWidth_ = spin(detail_, "haloWidth", 1.0, 30.0, 1.0, 0, tr(" px"));
  more->addRow(tr("Halo width"), haloWidth_);
  haloColour_ = new QComboBox(detail_);
  haloColour_->setObjectName("haloColour");
  for (const auto& c : haloColours()) {
    haloColour_->addItem(QString::fromStdString(c.first));
  }
  more->addRow(tr("Halo colour"), haloColour_);
  sampleDistance_ = spin(detail_, "sampleDistance", 0.25, 3.0, 0.25, 2, tr(" mm"));
  more->addRow(tr("Sample distance"), sampleDistance_);
  frameQuality_ = new QLabel(detail_);
  frameQuality_->setObjectName("frameQuality");
  more->addRow(tr("Frame shown"), frameQuality_);
  const char* contourNames[3] = {"contourKgc", "contourKgs", "contourKge"};
  const QString contourLabels[3] = {tr("Contour k_gc"), tr("Contour k_gs"), tr("Contour k_ge")};
  for (int k = 0; k < 3; ++k) {
    contour_[k] = spin(detail_, contourNames[k], 0.0, 10.0, 0.1, 2);
    more->addRow(contourLabels[k], contour_[k]);
  }
  localMipThreshold_ = spin(detail_, "localMipThreshold", -2000.0, 4000.0, 50.0, 0);
  more->addRow(tr("Local MIP threshold"), localMipThreshold_);
  auto* measure = new QPushButton(tr("Measure visibility in this view"), detail_);
  measure->setObjectName("measureVisibility");
  more->addRow(measure);
  visibility_ = new QTableWidget(0, 3, detail_);
  visibility_->setObjectName("visibilityTable");
  visibility_->setHorizontalHeaderLabels({tr("Object"), tr("Importance"), tr("Visibility")});
  visibility_->horizontalHeader()->setStretchLastSection(true);
  visibility_->verticalHeader()->hide();
  visibility_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  more->addRow(visibility_);
  connect(measure, &QPushButton::clicked, this, &RenderingPanel::visibilityRequested);
  detail_->hide();
  form->addRow(detail_);
  connect(toggle, &QToolButton::toggled, this, [this, toggle](bool on) {
    detail_->setVisible(on);
    toggle->setArrowType(on ? Qt::DownArrow : Qt::RightArrow);
  });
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
  connect(labels_, &QCheckBox::toggled, this, &RenderingPanel::emitChange);
  connect(shaded_, &QCheckBox::toggled, this, &RenderingPanel::emitChange);
  for (QDoubleSpinBox* b : {focusImportance_, bandImportance_[0], bandImportance_[1],
                            bandImportance_[2], contextImportance_, haloWidth_, sampleDistance_,
                            contour_[0], contour_[1], contour_[2], localMipThreshold_}) {
    connect(b, &QDoubleSpinBox::valueChanged, this, &RenderingPanel::emitChange);
  }
  connect(haloColour_, &QComboBox::currentIndexChanged, this, &RenderingPanel::emitChange);
}

RenderSettings RenderingPanel::settings() const {
  RenderSettings s;
  s.compositing = compositingChoices()[static_cast<std::size_t>(mode_->currentIndex())].second;
  s.cutout_slope = slope_->value();
  s.sparseness = sparsenessChoices()[static_cast<std::size_t>(sparseness_->currentIndex())].second;
  s.context_style = styleChoices()[static_cast<std::size_t>(style_->currentIndex())].second;
  s.halo = halo_->isChecked();
  s.labels = labels_->isChecked();
  s.shaded = shaded_->isChecked();
  s.context_preset =
      preset_->currentIndex() <= 0 ? std::string() : preset_->currentText().toStdString();
  s.focus_importance_scale = focusImportance_->value();
  for (std::size_t b = 0; b < 3; ++b) {
    s.band_importance[b] = bandImportance_[b]->value();
  }
  s.context_importance = contextImportance_->value();
  s.halo_width_px = haloWidth_->value();
  s.halo_rgb =
      haloColours()[static_cast<std::size_t>(std::max(0, haloColour_->currentIndex()))].second;
  s.sample_distance_mm = sampleDistance_->value();
  s.contour_kgc = contour_[0]->value();
  s.contour_kgs = contour_[1]->value();
  s.contour_kge = contour_[2]->value();
  s.local_mip_threshold = localMipThreshold_->value();
  return s;
}

void RenderingPanel::setSettings(const RenderSettings& s) {
  quiet_ = true;
  mode_->setCurrentIndex(indexOf(compositingChoices(), s.compositing));
  slope_->setValue(s.cutout_slope);
  sparseness_->setCurrentIndex(indexOf(sparsenessChoices(), s.sparseness));
  style_->setCurrentIndex(indexOf(styleChoices(), s.context_style));
  halo_->setChecked(s.halo);
  labels_->setChecked(s.labels);
  shaded_->setChecked(s.shaded);
  const int p = preset_->findText(QString::fromStdString(s.context_preset));
  preset_->setCurrentIndex(std::max(p, 0));
  focusImportance_->setValue(s.focus_importance_scale);
  for (std::size_t b = 0; b < 3; ++b) {
    bandImportance_[b]->setValue(s.band_importance[b]);
  }
  contextImportance_->setValue(s.context_importance);
  haloWidth_->setValue(s.halo_width_px);
  int colour = 0;
  for (std::size_t c = 0; c < haloColours().size(); ++c) {
    colour = haloColours()[c].second == s.halo_rgb ? static_cast<int>(c) : colour;
  }
  haloColour_->setCurrentIndex(colour);
  sampleDistance_->setValue(s.sample_distance_mm);
  contour_[0]->setValue(s.contour_kgc);
  contour_[1]->setValue(s.contour_kgs);
  contour_[2]->setValue(s.contour_kge);
  localMipThreshold_->setValue(s.local_mip_threshold);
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

void RenderingPanel::setFrameQuality(int downsample) {
  frameQuality_->setText(downsample <= 1 ? tr("full quality")
                                         : tr("preview (1/%1 size)").arg(downsample));
}

void RenderingPanel::setVisibility(const std::vector<importance::ObjectVisibility>& objects) {
  double importanceSum = 0.0;
  double visibilitySum = 0.0;
  for (const importance::ObjectVisibility& o : objects) {
    importanceSum += o.importance;
    visibilitySum += o.visibility;
  }
  const auto percent = [](double part, double sum) {
    return sum > 0.0 ? QStringLiteral("%1%").arg(100.0 * part / sum, 0, 'f', 1)
                     : QStringLiteral("-");
  };
  visibility_->setRowCount(static_cast<int>(objects.size()));
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const auto row = static_cast<int>(i);
    visibility_->setItem(row, 0, new QTableWidgetItem(QString::fromStdString(objects[i].name)));
    visibility_->setItem(row, 1,
                         new QTableWidgetItem(percent(objects[i].importance, importanceSum)));
    visibility_->setItem(row, 2,
                         new QTableWidgetItem(percent(objects[i].visibility, visibilitySum)));
  }
}

}  // namespace idv::plugin
