// The importance-driven plugin as a Qt plugin module: metadata (importance-plugin.json) and the
// entry object the host loads; the work is done by ImportancePlugin.
#include <QObject>

#include "idv/core/ResourceDir.h"
#include "idv/plugin/ImportancePlugin.h"

namespace idv::plugin {

class ImportancePluginModule : public QObject, public WorkstationPlugin {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID IDV_PLUGIN_IID FILE "importance-plugin.json")
  Q_INTERFACES(idv::plugin::WorkstationPlugin)

 public:
  ImportancePluginModule() : plugin_(resourceDir(), this) {}
  void attach(PluginHost& host) override { plugin_.attach(host); }
  void datasetChanged() override { plugin_.datasetChanged(); }
  void cursorChanged(const void* source) override { plugin_.cursorChanged(source); }
  [[nodiscard]] bool busy() const override { return plugin_.busy(); }

 private:
  ImportancePlugin plugin_;
};

}  // namespace idv::plugin

#include "ImportancePluginModule.moc"
