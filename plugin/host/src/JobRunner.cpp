#include "idv/plugin/JobRunner.h"

#include <QMetaObject>
#include <cmath>
#include <exception>

#include "idv/core/Errors.h"

namespace idv::plugin {

class JobRunner::Delegate final : public ProgressDelegate {
 public:
  Delegate(JobRunner* owner, const std::atomic<bool>& cancel) : owner_(owner), cancel_(cancel) {}
  void start(std::string_view task) override {
    task_ = QString::fromUtf8(task.data(), static_cast<qsizetype>(task.size()));
    last_ = -1;
    post(0.0);
  }
  bool update(double fraction) override {
    const int percent = static_cast<int>(std::lround(100.0 * std::clamp(fraction, 0.0, 1.0)));
    if (percent != last_.exchange(percent)) {
      post(percent / 100.0);
    }
    return !cancel_.load();
  }
  void complete() override { post(1.0); }

 private:
  void post(double fraction) {
    QMetaObject::invokeMethod(
        owner_, [o = owner_, t = task_, fraction] { emit o->progress(t, fraction); },
        Qt::QueuedConnection);
  }
  JobRunner* owner_;
  const std::atomic<bool>& cancel_;
  QString task_;
  std::atomic<int> last_{-1};
};

JobRunner::JobRunner(QObject* parent) : QObject(parent), thread_([this] { worker(); }) {}

JobRunner::~JobRunner() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    queue_.clear();
    cancel_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void JobRunner::run(Job job) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.push_back(std::move(job));
  }
  wake_.notify_all();
}

void JobRunner::cancel() {
  cancel_ = true;
}

void JobRunner::cancelAll() {
  std::lock_guard<std::mutex> lock(mutex_);
  queue_.clear();
  cancel_ = true;
}

bool JobRunner::busy() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return running_ || !queue_.empty() || undelivered_ > 0;
}

void JobRunner::worker() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return stop_ || !queue_.empty(); });
    if (stop_) {
      return;
    }
    Job job = std::move(queue_.front());
    queue_.pop_front();
    running_ = true;
    cancel_ = false;
    lock.unlock();
    const QString title = QString::fromStdString(job.title);
    QMetaObject::invokeMethod(
        this, [this, title] { emit started(title); }, Qt::QueuedConnection);
    bool ok = false;
    std::string message;
    try {
      Delegate delegate(this, cancel_);
      if (job.work) {
        job.work(delegate);
      }
      ok = true;
    } catch (const Cancelled&) {
      message = "cancelled";
    } catch (const std::exception& e) {
      message = e.what();
    }
    // done / failed and the signal on the UI thread, in this order; dropped if the runner is
    // destroyed first (Qt discards queued calls to a deleted object). The job counts as busy
    // until then, so nobody reads its result before done has applied it.
    {
      std::lock_guard<std::mutex> undelivered(mutex_);
      ++undelivered_;
    }
    QMetaObject::invokeMethod(
        this,
        [this, title, ok, message, done = std::move(job.done), failed = std::move(job.failed)] {
          QString text = QString::fromStdString(message);
          bool good = ok;
          if (good && done) {
            try {
              done();
            } catch (const std::exception& e) {
              good = false;
              text = QString::fromUtf8(e.what());
            }
          } else if (!good && failed) {
            failed(message);
          }
          {
            std::lock_guard<std::mutex> delivered(mutex_);
            --undelivered_;
          }
          emit finished(title, good, text);
        },
        Qt::QueuedConnection);
    lock.lock();
    running_ = false;
  }
}

}  // namespace idv::plugin
