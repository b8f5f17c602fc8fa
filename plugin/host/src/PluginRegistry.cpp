#include "idv/plugin/PluginRegistry.h"

#include <QDir>
#include <QFileInfo>
#include <QJsonArray>
#include <QLibrary>
#include <QPluginLoader>
#include <QSet>

namespace idv::plugin {
namespace {

bool writableByOthers(const QFileInfo& info) {
  return (info.permissions() & QFileDevice::WriteOther) != 0;
}

}  // namespace

QStringList PluginRegistry::hostCapabilities() {
  return {"dataset", "cursor", "views", "docks", "actions", "jobs"};
}

QStringList PluginRegistry::defaultFolders(const QString& appDir) {
  QStringList folders{QDir::cleanPath(appDir + "/../lib/idv/plugins")};
  const QString extra = qEnvironmentVariable("IDV_PLUGIN_PATH");
  for (const QString& f : extra.split(':', Qt::SkipEmptyParts)) {
    folders << QDir::cleanPath(f);
  }
  return folders;
}

std::optional<QString> PluginRegistry::refusal(const QString& file, const QJsonObject& qtMetaData) {
  const QFileInfo info(file);
  if (writableByOthers(info)) {
    return QStringLiteral("the file is writable by others");
  }
  if (writableByOthers(QFileInfo(info.absolutePath()))) {
    return QStringLiteral("its folder %1 is writable by others").arg(info.absolutePath());
  }
  if (qtMetaData.isEmpty()) {
    return QStringLiteral("not a Qt plugin (no plugin metadata)");
  }
  const QString iid = qtMetaData.value("IID").toString();
  if (iid != QStringLiteral(IDV_PLUGIN_IID)) {
    return QStringLiteral("interface %1, this host loads %2")
        .arg(iid.isEmpty() ? QStringLiteral("(none)") : iid, QStringLiteral(IDV_PLUGIN_IID));
  }
  const QJsonObject meta = qtMetaData.value("MetaData").toObject();
  if (meta.value("name").toString().isEmpty()) {
    return QStringLiteral("its metadata has no name");
  }
  const int api = meta.value("api_version").toInt(-1);
  if (api != kPluginApiVersion) {
    return QStringLiteral("plugin API version %1, this host has version %2")
        .arg(api)
        .arg(kPluginApiVersion);
  }
  const QStringList provided = hostCapabilities();
  for (const auto& r : meta.value("requires").toArray()) {
    if (!provided.contains(r.toString())) {
      return QStringLiteral("requires \"%1\", which this host does not provide").arg(r.toString());
    }
  }
  return std::nullopt;
}

std::vector<PluginRecord> PluginRegistry::discover(const QStringList& folders) {
  std::vector<PluginRecord> records;
  QSet<QString> names;
  QSet<QString> seenFiles;
  for (const QString& folder : folders) {
    const QDir dir(folder);
    if (!dir.exists()) {
      continue;
    }
    for (const QFileInfo& entry : dir.entryInfoList(QDir::Files, QDir::Name)) {
      const QString file = entry.canonicalFilePath();
      if (!QLibrary::isLibrary(file) || seenFiles.contains(file)) {
        continue;
      }
      seenFiles.insert(file);
      PluginRecord rec;
      rec.file = file;
      QPluginLoader loader(file);
      const QJsonObject qtMeta = loader.metaData();  // read from the file, nothing loaded
      const QJsonObject meta = qtMeta.value("MetaData").toObject();
      rec.name = meta.value("name").toString();
      rec.version = meta.value("version").toString();
      rec.description = meta.value("description").toString();
      for (const auto& r : meta.value("requires").toArray()) {
        rec.requirements << r.toString();
      }
      if (const auto why = refusal(file, qtMeta)) {
        rec.reason = *why;
      } else if (names.contains(rec.name)) {
        rec.reason = QStringLiteral("a plugin named %1 is already loaded").arg(rec.name);
      } else if (!loader.load()) {
        rec.reason = QStringLiteral("cannot be loaded: %1").arg(loader.errorString());
      } else {
        rec.instance = loader.instance();
        rec.plugin = qobject_cast<WorkstationPlugin*>(rec.instance);
        if (rec.plugin == nullptr) {
          rec.reason = QStringLiteral("does not implement the idv plugin interface");
          rec.instance = nullptr;
        } else {
          rec.loaded = true;
          names.insert(rec.name);
        }
      }
      records.push_back(rec);
    }
  }
  return records;
}

}  // namespace idv::plugin
