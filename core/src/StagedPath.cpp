#include "idv/core/StagedPath.h"

#include <atomic>
#include <string>
#include <system_error>

#include <unistd.h>

#include "idv/core/Errors.h"

namespace idv {

namespace fs = std::filesystem;

namespace {
std::atomic<unsigned> g_counter{0};
}

StagedPath::StagedPath(fs::path target) : target_(std::move(target)) {
  fs::path parent = target_.parent_path();
  if (parent.empty()) {
    parent = ".";
  }
  // Hidden, unique, and ending in the target's own name so tools that pick a format by
  // extension (ITK's writers: .nii.gz, .nrrd) treat the temporary like the target.
  temp_ = parent / (".idv-part-" + std::to_string(::getpid()) + "-" + std::to_string(g_counter++) +
                    "-" + target_.filename().string());
}

StagedPath::~StagedPath() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(temp_, ec);
  }
}

void StagedPath::commit() {
  std::error_code ec;
  if (fs::exists(target_, ec)) {
    // Replace a file or an empty folder; never a folder that holds something.
    if (fs::is_directory(target_) && !fs::is_empty(target_)) {
      throw InputError(target_.string() + ": exists and is not empty; not replaced");
    }
    fs::remove(target_, ec);
    if (ec) {
      throw InputError(target_.string() + ": cannot replace existing output: " + ec.message());
    }
  }
  fs::rename(temp_, target_, ec);
  if (ec) {
    throw InputError(target_.string() +
                     ": cannot move finished output into place: " + ec.message());
  }
  committed_ = true;
}

}  // namespace idv
