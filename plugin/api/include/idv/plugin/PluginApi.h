// The contract between the workstation host and its plugins. The host gives a plugin the open
// dataset, the shared cursor (LPS mm), places for views, docks and menu actions, and a job runner
// with progress and cancel; a plugin provides views and tools for the dataset. Only pure virtual
// interfaces and plain data cross the boundary, so a plugin never depends on the host's code.
// The IID carries the API version: a plugin built against another version is refused before
// it is loaded (its metadata also names `api_version`, checked against kPluginApiVersion).
#pragma once

#include <QString>
#include <QtPlugin>
#include <functional>
#include <memory>
#include <string>

#include "idv/core/Progress.h"
#include "idv/plugin/Dataset.h"
#include "idv/views/SliceCursor.h"

class QAction;
class QDockWidget;
class QWidget;

namespace idv::plugin {

inline constexpr int kPluginApiVersion = 1;
#define IDV_PLUGIN_IID "org.idv.WorkstationPlugin/1"

/// A background job: `work` runs on the host's worker thread and reports through the delegate
/// (cancel makes ProgressScope::update throw idv::Cancelled); `done` or `failed` then run on the
/// UI thread (`failed` gets the error text, "cancelled" after a cancel).
struct Job {
  std::string title;
  std::function<void(ProgressDelegate&)> work;
  std::function<void()> done;
  std::function<void(const std::string&)> failed;
};

class PluginHost {
 public:
  PluginHost() = default;
  PluginHost(const PluginHost&) = delete;
  PluginHost& operator=(const PluginHost&) = delete;
  virtual ~PluginHost() = default;

  /// The open dataset, or null before one is opened.
  [[nodiscard]] virtual std::shared_ptr<const Dataset> dataset() const = 0;
  /// The cursor every view shares; after moving it call cursorMoved(this view's plugin).
  [[nodiscard]] virtual std::shared_ptr<views::SliceCursor> cursor() = 0;
  virtual void cursorMoved(const void* source) = 0;
  /// Adds a main view (a tab of the central area); the host takes ownership.
  virtual void addView(QWidget* view, const QString& title) = 0;
  /// Adds a dock on the right; the host takes ownership.
  virtual void addDock(QDockWidget* dock) = 0;
  /// Adds an action to the menu of that name (created when missing).
  virtual void addAction(const QString& menu, QAction* action) = 0;
  /// Queues a background job (one runs at a time; the status bar shows progress and Cancel).
  virtual void runJob(Job job) = 0;
  virtual void showStatus(const QString& message) = 0;
};

class WorkstationPlugin {
 public:
  WorkstationPlugin() = default;
  WorkstationPlugin(const WorkstationPlugin&) = delete;
  WorkstationPlugin& operator=(const WorkstationPlugin&) = delete;
  virtual ~WorkstationPlugin() = default;

  /// Called once after loading: create the views, docks and actions.
  virtual void attach(PluginHost& host) = 0;
  /// The host opened a new dataset (host.dataset()).
  virtual void datasetChanged() = 0;
  /// Another view moved the shared cursor.
  virtual void cursorChanged(const void* source) = 0;
  /// True while the plugin's views are still producing their final picture (e.g. a 3D frame
  /// rendering); the host waits for false before a screenshot.
  [[nodiscard]] virtual bool busy() const { return false; }
};

}  // namespace idv::plugin

Q_DECLARE_INTERFACE(idv::plugin::WorkstationPlugin, IDV_PLUGIN_IID)
