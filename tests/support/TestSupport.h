// Helpers shared by the test suites: temporary folders and running external validators.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>

namespace idv::test {

/// A fresh, empty folder under the system temp dir, removed when the object goes.
class TempDir {
 public:
  explicit TempDir(const std::string& tag);
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir();
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& s) const { return path_ / s; }

 private:
  std::filesystem::path path_;
};

/// Runs a shell command, returns its exit status and captures stdout+stderr in `output`.
int run(const std::string& command, std::string* output = nullptr);

/// True when `program` is on PATH.
bool haveProgram(const std::string& program);

/// What `f` threw (its what()), or "(no error)": for asserting an error message exactly.
std::string errorOf(const std::function<void()>& f);

}  // namespace idv::test
