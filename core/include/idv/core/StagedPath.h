// Write-then-rename for outputs: a StagedPath hands out a temporary sibling of the target
// (file or folder); commit() renames it onto the target, and the destructor removes it when
// commit() never ran, so a failed job leaves neither a partial nor a stale output behind.
#pragma once

#include <filesystem>

namespace idv {

class StagedPath {
 public:
  explicit StagedPath(std::filesystem::path target);
  StagedPath(const StagedPath&) = delete;
  StagedPath& operator=(const StagedPath&) = delete;
  ~StagedPath();

  /// The temporary path to write to (same folder as the target, hidden name).
  [[nodiscard]] const std::filesystem::path& temp() const { return temp_; }
  [[nodiscard]] const std::filesystem::path& target() const { return target_; }
  /// Moves the temporary path onto the target. An existing file or empty folder is replaced;
  /// a non-empty folder is never removed (InputError).
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  bool committed_ = false;
};

}  // namespace idv
