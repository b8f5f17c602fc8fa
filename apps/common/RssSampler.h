// Resident memory of a benchmark process (idv bench and the bench/ programs): the peak so far
// (getrusage), the current resident set (/proc/self/statm), and a sampler that records it every 5
// ms on its own thread so that a stage's or a run's peak can be read off its time window. MB = 2^20
// bytes.
#pragma once

#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <thread>
#include <utility>
#include <vector>

namespace idv::bench {

inline double peakRssMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

inline double currentRssMb() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0;
  long resident = 0;
  statm >> pages >> resident;
  return static_cast<double>(resident) * 4096.0 / (1024.0 * 1024.0);
}

/// Samples the resident set every 5 ms on its own thread, so each detection stage's peak
/// resident memory can be read off its time window.
class RssSampler {
 public:
  RssSampler() : t0_(std::chrono::steady_clock::now()), thread_([this] { loop(); }) {}
  RssSampler(const RssSampler&) = delete;
  RssSampler& operator=(const RssSampler&) = delete;
  ~RssSampler() { stop(); }
  void stop() {
    if (thread_.joinable()) {
      stop_ = true;
      thread_.join();
    }
  }
  /// Milliseconds since construction (the sampler's clock).
  [[nodiscard]] double nowMs() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0_)
        .count();
  }
  /// Largest resident size (MB) sampled in [from_ms, to_ms] after construction. Read it after
  /// stop() (the samples are written by the sampling thread).
  [[nodiscard]] double peakIn(double from_ms, double to_ms) const {
    double peak = 0.0;
    double before = 0.0;  // a stage shorter than the sampling period: the last sample before
    for (const auto& [t, mb] : samples_) {
      if (t >= from_ms && t <= to_ms + 5.0) {
        peak = std::max(peak, mb);
      } else if (t < from_ms) {
        before = mb;
      }
    }
    return peak > 0.0 ? peak : before;
  }

 private:
  void loop() {
    while (!stop_) {
      samples_.emplace_back(nowMs(), currentRssMb());
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  std::chrono::steady_clock::time_point t0_;
  std::atomic<bool> stop_{false};
  std::vector<std::pair<double, double>> samples_;
  std::thread thread_;
};

}  // namespace idv::bench
