#include "idv/plugin/DcePanel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSlider>
#include <QVBoxLayout>
#include <QtCharts/QChart>
#include <QtCharts/QChartView>
#include <QtCharts/QLineSeries>
#include <QtCharts/QValueAxis>
#include <algorithm>

namespace idv::plugin {

DcePanel::DcePanel(QWidget* parent) : QWidget(parent) {
  setObjectName("dcePanel");
  phase_ = new QSlider(Qt::Horizontal, this);
  phase_->setObjectName("phaseSlider");
  phase_->setRange(0, 0);
  phaseLabel_ = new QLabel(this);
  source_ = new QComboBox(this);
  source_->setObjectName("curveSource");
  source_->addItems({tr("Curve over the selected lesion"), tr("Curve at the cursor (3x3x3)")});
  series_ = new QLineSeries;
  auto* chart = new QChart;
  chart->addSeries(series_);
  chart->legend()->hide();
  axisX_ = new QValueAxis;
  axisX_->setTitleText(tr("time (s)"));
  axisY_ = new QValueAxis;
  axisY_->setTitleText(tr("enhancement (%)"));
  chart->addAxis(axisX_, Qt::AlignBottom);
  chart->addAxis(axisY_, Qt::AlignLeft);
  series_->attachAxis(axisX_);
  series_->attachAxis(axisY_);
  chart_ = new QChartView(chart, this);
  chart_->setObjectName("enhancementChart");
  chart_->setMinimumHeight(140);
  type_ = new QLabel(this);
  type_->setObjectName("curveType");
  measures_ = new QLabel(this);
  measures_->setObjectName("tumourMeasures");
  measures_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  display_ = new QComboBox(this);
  display_->setObjectName("sliceDisplay");
  display_->addItems(
      {tr("Slices show the phase"), tr("Slices show the subtraction (phase - pre)")});
  kinetics_ = new QCheckBox(tr("Kinetic map"), this);
  kinetics_->setObjectName("kineticMapOverlay");
  auto* legend = new QLabel(this);
  legend->setObjectName("kineticMapLegend");
  legend->setText(
      tr("<span style='color:#286eff'>&#9632;</span> persistent "
         "<span style='color:#ffdc00'>&#9632;</span> plateau "
         "<span style='color:#eb1e1e'>&#9632;</span> washout "
         "(initial enhancement &ge; 50%)"));
  context3d_ = new QComboBox(this);
  context3d_->setObjectName("context3d");
  context3d_->setToolTip(tr("What the 3D view shows around the tumour"));
  export_ = new QPushButton(tr("Export tumour surface (STL)..."), this);
  export_->setObjectName("exportStl");
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(phaseLabel_);
  layout->addWidget(phase_);
  layout->addWidget(source_);
  layout->addWidget(chart_);
  layout->addWidget(type_);
  layout->addWidget(measures_);
  auto* slices = new QHBoxLayout;
  slices->addWidget(display_);
  slices->addWidget(kinetics_);
  layout->addLayout(slices);
  layout->addWidget(legend);
  auto* bottom = new QHBoxLayout;  // one row: a taller dock would make the window taller
  bottom->addWidget(context3d_);
  bottom->addWidget(export_);
  layout->addLayout(bottom);
  connect(phase_, &QSlider::valueChanged, this, [this](int p) {
    const double t = p >= 0 && static_cast<std::size_t>(p) < times_.size()
                         ? times_[static_cast<std::size_t>(p)]
                         : 0.0;
    phaseLabel_->setText(tr("Phase %1 of %2 (%3 s)").arg(p + 1).arg(phase_->maximum() + 1).arg(t));
    emit phaseChanged(p);
  });
  connect(source_, &QComboBox::currentIndexChanged, this, [this] { emit curveSourceChanged(); });
  connect(export_, &QPushButton::clicked, this, [this] { emit exportStlRequested(); });
  connect(display_, &QComboBox::currentIndexChanged, this, [this] { emit sliceDisplayChanged(); });
  connect(kinetics_, &QCheckBox::toggled, this, [this] { emit sliceDisplayChanged(); });
  connect(context3d_, &QComboBox::currentIndexChanged, this, [this] { emit context3dChanged(); });
}

void DcePanel::setDataset(const std::shared_ptr<const Dataset>& dataset, std::size_t phase) {
  const QSignalBlocker block(phase_);
  const int n = dataset ? static_cast<int>(dataset->phases.size()) : 1;
  times_ = dataset ? dataset->phase_times_s : std::vector<double>{};
  phase_->setRange(0, std::max(0, n - 1));
  phase_->setValue(static_cast<int>(phase));
  phaseLabel_->setText(tr("Phase %1 of %2").arg(phase + 1).arg(n));
  const bool mask = dataset && dataset->mask;
  {
    const QSignalBlocker b1(display_);
    const QSignalBlocker b2(kinetics_);
    const QSignalBlocker b3(context3d_);
    display_->setCurrentIndex(0);
    kinetics_->setChecked(false);
    const bool dce = dataset && dataset->isDce();
    const bool kinetic = dce && dataset->phases.size() >= 3;
    display_->setEnabled(dce);
    kinetics_->setEnabled(kinetic);
    context3d_->clear();
    context3d_->addItem(tr("3D context: the phase"), static_cast<int>(DceContextKind::Phase));
    if (dce) {
      context3d_->addItem(tr("3D context: the early subtraction"),
                          static_cast<int>(DceContextKind::Subtraction));
    }
    if (kinetic) {
      context3d_->addItem(tr("3D context: the subtraction in kinetic colours"),
                          static_cast<int>(DceContextKind::KineticMap));
    }
    context3d_->setEnabled(dce);
  }
  source_->setCurrentIndex(mask ? 0 : 1);
  export_->setEnabled(mask);
  measures_->setText(mask ? tr("measuring...") : tr("no tumour mask"));
}

bool DcePanel::showSubtraction() const {
  return display_->currentIndex() == 1;
}

bool DcePanel::showKineticMap() const {
  return kinetics_->isChecked();
}

DceContextKind DcePanel::context3d() const {
  return static_cast<DceContextKind>(context3d_->currentData().toInt());
}

void DcePanel::setContext3d(DceContextKind kind) {
  const int i = context3d_->findData(static_cast<int>(kind));
  if (i >= 0) {
    context3d_->setCurrentIndex(i);
  }
}

bool DcePanel::curveOverMask() const {
  return source_->currentIndex() == 0;
}

int DcePanel::phase() const {
  return phase_->value();
}

int DcePanel::curvePoints() const {
  return static_cast<int>(series_->count());
}

void DcePanel::showCurve(const EnhancementCurve& curve, const QString& where) {
  QList<QPointF> points;
  double lo = 0.0;
  double hi = 10.0;
  for (std::size_t p = 0; p < curve.relative.size(); ++p) {
    const double pct = 100.0 * curve.relative[p];
    points.append(QPointF(curve.times_s[p], pct));
    lo = std::min(lo, pct);
    hi = std::max(hi, pct);
  }
  series_->replace(points);
  axisX_->setRange(0.0, curve.times_s.empty() ? 1.0 : std::max(1.0, curve.times_s.back()));
  axisY_->setRange(lo - 5.0, hi + 5.0);
  curveType_ = QString::fromStdString(curve.type);
  type_->setText(curve.type.empty()
                     ? tr("%1: type unknown (needs 3 phases and a baseline signal)").arg(where)
                     : tr("%1: %2 (%3 voxels)").arg(where, curveType_).arg(curve.voxels));
}

void DcePanel::showLesion(const breast::LesionReport& lesion, const std::vector<double>& times_s) {
  EnhancementCurve c;
  c.times_s = times_s;
  c.signal = lesion.curve.signal;
  c.relative = lesion.curve.relative;
  c.voxels = lesion.measures.voxels;
  if (lesion.curve.kinetics) {
    c.type = std::string(breast::toString(lesion.curve.kinetics->type)) + ", " +
             std::string(breast::toString(lesion.curve.kinetics->initial)) + " uptake";
  }
  showCurve(c, QString::fromStdString(lesion.lesion.name));
  curveType_ =
      lesion.curve.kinetics
          ? QString::fromStdString(std::string(breast::toString(lesion.curve.kinetics->type)))
          : QString();
  const breast::LesionMeasures& m = lesion.measures;
  const auto distance = [](const std::optional<double>& d, const QString& what) {
    return d ? tr("to the %1 %2 mm").arg(what).arg(*d, 0, 'f', 1)
             : tr("to the %1: not found").arg(what);
  };
  measures_->setText(tr("%1: volume %2 mL, largest diameter %3 mm\n"
                        "extent LR %4 x AP %5 x CC %6 mm\n%7\n%8\n%9")
                         .arg(QString::fromStdString(lesion.lesion.name))
                         .arg(m.volume_mm3 / 1000.0, 0, 'f', 2)
                         .arg(m.largest_diameter_mm, 0, 'f', 1)
                         .arg(m.extent_mm[0], 0, 'f', 1)
                         .arg(m.extent_mm[1], 0, 'f', 1)
                         .arg(m.extent_mm[2], 0, 'f', 1)
                         .arg(distance(m.distance_to_skin_mm, tr("skin")),
                              distance(m.distance_to_chest_wall_mm, tr("chest wall")),
                              distance(m.distance_to_nipple_mm, tr("nipple"))));
}

}  // namespace idv::plugin
