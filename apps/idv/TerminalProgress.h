// The CLI's progress delegate: a bar on stderr when it is a terminal, one line per task
// otherwise (logs stay readable). Ctrl-C is left to the shell.
#pragma once

#include <chrono>
#include <mutex>
#include <string>

#include "idv/core/Progress.h"

namespace idv::cli {

class TerminalProgress final : public ProgressDelegate {
 public:
  TerminalProgress();
  void start(std::string_view task) override;
  bool update(double fraction) override;
  void complete() override;

 private:
  std::mutex mutex_;
  std::string task_;
  bool tty_ = false;
  int lastPercent_ = -1;
  std::chrono::steady_clock::time_point started_;
};

}  // namespace idv::cli
