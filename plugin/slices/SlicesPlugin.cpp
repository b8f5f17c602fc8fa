// A minimal second plugin, proof that the plugin interface is not shaped around the
// importance-driven one: plain slice reading, one large viewer of a chosen orientation with the
// window/level presets, on the host's shared cursor.
#include <QComboBox>
#include <QHBoxLayout>
#include <QObject>
#include <QPointer>
#include <QVBoxLayout>
#include <QWidget>

#include "idv/plugin/PluginApi.h"
#include "idv/views/SliceViewer.h"

namespace idv::plugin {

class SlicesPlugin : public QObject, public WorkstationPlugin {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID IDV_PLUGIN_IID FILE "slices-plugin.json")
  Q_INTERFACES(idv::plugin::WorkstationPlugin)

 public:
  void attach(PluginHost& host) override {
    host_ = &host;
    auto* page = new QWidget;
    page->setObjectName("slicesPage");
    auto* orientation = new QComboBox(page);
    orientation->setObjectName("slicesOrientation");
    orientation->addItems({tr("Axial"), tr("Coronal"), tr("Sagittal")});
    window_ = new QComboBox(page);
    window_->setObjectName("slicesWindow");
    for (const views::WindowLevel& w : views::ctWindowPresets()) {
      window_->addItem(QString::fromStdString(w.name));
    }
    auto* bar = new QHBoxLayout;
    bar->addWidget(orientation);
    bar->addWidget(window_);
    bar->addStretch();
    auto* layout = new QVBoxLayout(page);
    layout->addLayout(bar);
    stack_ = new QWidget(page);
    stackLayout_ = new QVBoxLayout(stack_);
    stackLayout_->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(stack_, 1);
    makeViewer(views::SliceOrientation::Axial);
    connect(orientation, &QComboBox::currentIndexChanged, page, [this](int i) {
      makeViewer(static_cast<views::SliceOrientation>(i));
      datasetChanged();
    });
    connect(window_, &QComboBox::currentIndexChanged, page, [this](int i) {
      const auto presets = views::ctWindowPresets();
      if (viewer_ && i >= 0 && static_cast<std::size_t>(i) < presets.size()) {
        viewer_->setWindow(presets[static_cast<std::size_t>(i)]);
      }
    });
    host.addView(page, tr("Slices"));
  }

  void datasetChanged() override {
    const auto d = host_->dataset();
    if (viewer_ && d) {
      viewer_->setVolume(d->phases.front(), host_->cursor());
    }
  }

  void cursorChanged(const void* source) override {
    if (source != this && viewer_) {
      viewer_->refresh();
    }
  }

 private:
  void makeViewer(views::SliceOrientation o) {
    delete viewer_;
    viewer_ = new views::SliceViewer(o, stack_);
    viewer_->setObjectName("slicesViewer");
    stackLayout_->addWidget(viewer_);
    connect(viewer_, &views::SliceViewer::cursorMoved, viewer_,
            [this] { host_->cursorMoved(this); });
  }

  PluginHost* host_ = nullptr;
  QPointer<QWidget> stack_;
  QVBoxLayout* stackLayout_ = nullptr;
  QPointer<views::SliceViewer> viewer_;
  QPointer<QComboBox> window_;
};

}  // namespace idv::plugin

#include "SlicesPlugin.moc"
