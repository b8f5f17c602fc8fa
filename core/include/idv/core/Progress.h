// Progress reporting for long jobs (DICOM scan and load, detection, global VPImC), after
// ITK-SNAP's AbstractProgressDelegate: the logic calls start / update / complete and stays
// toolkit-free; the CLI shows a terminal bar, the workstation a progress bar with Cancel.
// update() returning false asks the job to stop; the job then throws idv::Cancelled.
#pragma once

#include <atomic>
#include <string_view>

namespace idv {

class ProgressDelegate {
 public:
  ProgressDelegate() = default;
  ProgressDelegate(const ProgressDelegate&) = delete;
  ProgressDelegate& operator=(const ProgressDelegate&) = delete;
  virtual ~ProgressDelegate() = default;

  virtual void start(std::string_view task) = 0;
  /// fraction in [0, 1]; return false to cancel. May be called from worker threads.
  virtual bool update(double fraction) = 0;
  virtual void complete() = 0;
};

/// RAII: starts a task on construction and completes it on destruction, so a task can never
/// be left running in the UI, even when the job throws. A null delegate is allowed.
class ProgressScope {
 public:
  ProgressScope(ProgressDelegate* delegate, std::string_view task) : delegate_(delegate) {
    if (delegate_ != nullptr) {
      delegate_->start(task);
    }
  }
  ProgressScope(const ProgressScope&) = delete;
  ProgressScope& operator=(const ProgressScope&) = delete;
  ~ProgressScope() {
    if (delegate_ != nullptr) {
      delegate_->complete();
    }
  }
  /// Reports progress; throws idv::Cancelled when the delegate asks to stop.
  void update(double fraction);

 private:
  ProgressDelegate* delegate_;
};

/// A step of a longer job: forwards update(f) to `parent` as lo + f (hi - lo), so a function that
/// reports 0..1 of its own work fills its share of the caller's bar, and a cancel reaches it.
/// start and complete are the caller's (its ProgressScope); a null parent is allowed.
class ProgressRange final : public ProgressDelegate {
 public:
  ProgressRange(ProgressDelegate* parent, double lo, double hi)
      : parent_(parent), lo_(lo), hi_(hi) {}
  void start(std::string_view) override {}
  bool update(double fraction) override {
    return parent_ == nullptr || parent_->update(lo_ + fraction * (hi_ - lo_));
  }
  void complete() override {}

 private:
  ProgressDelegate* parent_;
  double lo_;
  double hi_;
};

/// A delegate that only records cancellation requests (for API users and tests).
class CancelFlag final : public ProgressDelegate {
 public:
  void start(std::string_view) override {}
  bool update(double fraction) override {
    last_ = fraction;
    return !cancel_.load();
  }
  void complete() override {}
  void cancel() { cancel_ = true; }
  [[nodiscard]] double last() const { return last_; }

 private:
  std::atomic<bool> cancel_{false};
  std::atomic<double> last_{0.0};
};

}  // namespace idv
