#include "idv/core/ResourceDir.h"

#include <cstdlib>
#include <system_error>

namespace idv {

namespace fs = std::filesystem;

namespace {

/// The folder of the running program (/proc/self/exe), empty when it cannot be read.
fs::path programDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

}  // namespace

fs::path resourceDir() {
  if (const char* env = std::getenv("IDV_RESOURCES"); env != nullptr && *env != '\0') {
    return env;
  }
  const fs::path dir = programDir();
  if (!dir.empty()) {
    fs::path installed = dir.parent_path() / "share" / "idv";
    std::error_code ec;
    if (fs::is_directory(installed, ec)) {
      return installed;
    }
  }
  return IDV_SOURCE_RESOURCES_DIR;
}

}  // namespace idv
