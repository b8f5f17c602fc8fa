// A plugin that needs a capability this host does not offer: refused from its metadata.
#include <QObject>

#include "idv/plugin/PluginApi.h"

class NeedsMorePlugin : public QObject, public idv::plugin::WorkstationPlugin {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID IDV_PLUGIN_IID FILE "needs-more.json")
  Q_INTERFACES(idv::plugin::WorkstationPlugin)

 public:
  void attach(idv::plugin::PluginHost&) override {}
  void datasetChanged() override {}
  void cursorChanged(const void*) override {}
};

#include "NeedsMorePlugin.moc"
