// libFuzzer target: the DICOM reader as a PACS export feeds it. The input becomes one file in
// an empty folder -- a DICOM file, or (first byte odd) a DICOMDIR -- which is scanned and every
// series found loaded (memory limit 256 MB). Expected outcomes: a loaded series, or
// idv::InputError / GeometryError naming the file; anything else (a crash, an ASan or UBSan
// report, another exception, a hang) is a bug.
#include <unistd.h>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>

#include "idv/core/Errors.h"
#include "idv/dicom/Scanner.h"
#include "idv/dicom/SeriesLoader.h"

namespace {

/// The per-process scratch folder; removed when the fuzzer exits (libFuzzer ends with exit()).
struct WorkDir {
  std::filesystem::path path;
  WorkDir()
      : path(std::filesystem::temp_directory_path() /
             ("idv-fuzz-dicom-" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path);
  }
  WorkDir(const WorkDir&) = delete;
  WorkDir& operator=(const WorkDir&) = delete;
  ~WorkDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

const std::filesystem::path& workDir() {
  static const WorkDir dir;
  return dir.path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) {
    return 0;
  }
  const bool dicomdir = (data[0] & 1) != 0;
  const std::filesystem::path& dir = workDir();
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    std::filesystem::remove_all(e.path());
  }
  const std::filesystem::path file = dir / (dicomdir ? "DICOMDIR" : "image.dcm");
  {
    std::ofstream out(file, std::ios::binary);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  try {
    const idv::dicom::ScanResult scan = idv::dicom::scan(dir, {1});
    idv::dicom::LoadOptions options;
    options.memory_limit_bytes = 256ull << 20;
    options.threads = 1;
    for (const idv::dicom::SeriesInfo* s : scan.allSeries()) {
      for (std::size_t stack = 0; stack < s->stacks.size(); ++stack) {
        try {
          (void)idv::dicom::loadSeries(*s, stack, options);
        } catch (const idv::InputError&) {
        } catch (const idv::GeometryError&) {
        }
      }
    }
  } catch (const idv::InputError&) {
  } catch (const idv::GeometryError&) {
  }
  return 0;
}
