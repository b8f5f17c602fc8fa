// The host's background jobs (loading, detection, best view): one worker thread runs them in
// order; progress and the end of each job come back to the UI thread as signals, and `done` /
// `failed` run there. cancel() stops the running job at its next progress report. Destroying the
// runner cancels everything and joins the worker, so no job outlives the window.
#pragma once

#include <QObject>
#include <QString>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>

#include "idv/plugin/PluginApi.h"

namespace idv::plugin {

class JobRunner : public QObject {
  Q_OBJECT

 public:
  explicit JobRunner(QObject* parent = nullptr);
  ~JobRunner() override;
  JobRunner(const JobRunner&) = delete;
  JobRunner& operator=(const JobRunner&) = delete;

  void run(Job job);
  /// Cancels the running job (queued ones still run).
  void cancel();
  /// Cancels the running job and drops the queued ones.
  void cancelAll();
  /// True while a job runs or waits, and until its `done` / `failed` has run on the UI thread
  /// (a job whose work ended but whose result is not yet applied is not finished).
  [[nodiscard]] bool busy() const;

 signals:
  void started(const QString& title);
  /// fraction in [0, 1], at most every 1% (the task is the job's current stage).
  void progress(const QString& task, double fraction);
  /// ok: done ran; otherwise `message` says why (the exception's text, or "cancelled").
  void finished(const QString& title, bool ok, const QString& message);

 private:
  class Delegate;
  void worker();

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Job> queue_;
  bool running_ = false;
  int undelivered_ = 0;  // jobs whose work ended, their done / failed not yet run
  bool stop_ = false;
  std::atomic<bool> cancel_{false};
  std::thread thread_;
};

}  // namespace idv::plugin
