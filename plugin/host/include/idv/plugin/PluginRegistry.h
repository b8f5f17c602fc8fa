// Finds and loads the workstation's plugins: every shared library in the configured folders
// (the install's plugin folder, then IDV_PLUGIN_PATH) is inspected before it is loaded -- a file
// or folder writable by others, metadata with another IID or API version, or a requirement the
// host does not provide refuses it with the reason, and so does a failed load or a second plugin
// of the same name. Plugins are never looked for anywhere else. The records feed Help > Plugins.
#pragma once

#include <QJsonObject>
#include <QObject>
#include <QString>
#include <QStringList>
#include <optional>
#include <vector>

#include "idv/plugin/PluginApi.h"

namespace idv::plugin {

struct PluginRecord {
  QString file;  ///< absolute path
  QString name;
  QString version;
  QString description;
  QStringList requirements;  ///< capabilities it needs from the host
  bool loaded = false;
  QString reason;               ///< why it was refused (empty when loaded)
  QObject* instance = nullptr;  ///< the plugin's root object (lives until the process ends)
  WorkstationPlugin* plugin = nullptr;
};

class PluginRegistry {
 public:
  /// What this host provides; a plugin requiring anything else is refused.
  static QStringList hostCapabilities();
  /// `<appDir>/../lib/idv/plugins`, then the folders of IDV_PLUGIN_PATH (':'-separated).
  static QStringList defaultFolders(const QString& appDir);
  /// Why a plugin file with this Qt metadata must not be loaded; nullopt when it may be.
  static std::optional<QString> refusal(const QString& file, const QJsonObject& qtMetaData);

  /// Inspects and loads every plugin of `folders` (in order; a folder that does not exist is
  /// skipped). Returns one record per plugin file, loaded or refused.
  std::vector<PluginRecord> discover(const QStringList& folders);
};

}  // namespace idv::plugin
