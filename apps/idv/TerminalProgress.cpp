#include "TerminalProgress.h"

#include <cmath>
#include <cstdio>

#include <unistd.h>

namespace idv::cli {

TerminalProgress::TerminalProgress() : tty_(::isatty(STDERR_FILENO) != 0) {}

void TerminalProgress::start(std::string_view task) {
  std::lock_guard<std::mutex> lock(mutex_);
  task_ = task;
  lastPercent_ = -1;
  started_ = std::chrono::steady_clock::now();
  if (!tty_) {
    std::fprintf(stderr, "%s ...\n", task_.c_str());
  }
}

bool TerminalProgress::update(double fraction) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto percent = static_cast<int>(std::lround(fraction * 100.0));
  if (tty_ && percent != lastPercent_) {
    const int filled = percent * 30 / 100;
    std::fprintf(stderr, "\r%-36.36s [%.*s%*s] %3d%%", task_.c_str(), filled,
                 "##############################", 30 - filled, "", percent);
    std::fflush(stderr);
  }
  lastPercent_ = percent;
  return true;
}

void TerminalProgress::complete() {
  std::lock_guard<std::mutex> lock(mutex_);
  const double s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  if (tty_) {
    std::fprintf(stderr, "\r%-36.36s done in %.1f s%30s\n", task_.c_str(), s, "");
  } else {
    std::fprintf(stderr, "%s done in %.1f s\n", task_.c_str(), s);
  }
}

}  // namespace idv::cli
