// A plugin with the right IID but a future plugin API version in its metadata: refused
// before it is loaded.
#include <QObject>

#include "idv/plugin/PluginApi.h"

class WrongVersionPlugin : public QObject, public idv::plugin::WorkstationPlugin {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID IDV_PLUGIN_IID FILE "wrong-version.json")
  Q_INTERFACES(idv::plugin::WorkstationPlugin)

 public:
  void attach(idv::plugin::PluginHost&) override {}
  void datasetChanged() override {}
  void cursorChanged(const void*) override {}
};

#include "WrongVersionPlugin.moc"
