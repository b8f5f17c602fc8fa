#include "RetrievalFolder.h"

#include <atomic>
#include <map>
#include <system_error>

#include <unistd.h>

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcfilefo.h>

#include "idv/core/Errors.h"

namespace idv::dicom::net {

namespace fs = std::filesystem;

bool isUid(const std::string& s) {
  if (s.empty() || s.size() > 64) {
    return false;
  }
  for (const char c : s) {
    if ((c < '0' || c > '9') && c != '.') {
      return false;
    }
  }
  return true;
}

RetrievalFolder::RetrievalFolder(const fs::path& out) : out_(out) {
  static std::atomic<int> counter{0};
  std::error_code ec;
  fs::create_directories(out_, ec);
  if (ec || !fs::is_directory(out_)) {
    throw InputError(out_.string() + ": cannot create the dataset folder (" + ec.message() + ")");
  }
  incoming_ = out_ / (".idv-retrieving-" + std::to_string(::getpid()) + "-" +
                      std::to_string(counter.fetch_add(1)));
  fs::create_directory(incoming_, ec);
  if (ec) {
    throw InputError(incoming_.string() + ": cannot create (" + ec.message() + ")");
  }
}

RetrievalFolder::~RetrievalFolder() {
  std::error_code ec;
  fs::remove_all(incoming_, ec);
}

RetrieveResult RetrievalFolder::commit() {
  std::map<std::string, std::vector<fs::path>> bySeries;
  for (const auto& e : fs::directory_iterator(incoming_)) {
    DcmFileFormat ff;
    if (ff.loadFileUntilTag(e.path().c_str(), EXS_Unknown, EGL_noChange, DCM_MaxReadLength,
                            ERM_autoDetect, DCM_PixelData)
            .bad()) {
      throw InputError(e.path().string() + ": received, but not a DICOM file");
    }
    OFString series;
    ff.getDataset()->findAndGetOFString(DCM_SeriesInstanceUID, series);
    if (!isUid(series.c_str())) {
      throw InputError(e.path().string() + ": received without a usable Series Instance UID");
    }
    bySeries[series.c_str()].push_back(e.path());
  }
  RetrieveResult r;
  for (const auto& [uid, files] : bySeries) {
    const fs::path staged = incoming_ / ("series-" + uid);
    fs::create_directory(staged);
    for (const auto& f : files) {
      fs::rename(f, staged / f.filename());
    }
    const fs::path target = out_ / uid;
    std::error_code ec;
    fs::remove_all(target, ec);  // the series again, complete
    fs::rename(staged, target);
    r.series.push_back({uid, target, static_cast<int>(files.size())});
    r.instances += static_cast<int>(files.size());
  }
  return r;
}

}  // namespace idv::dicom::net
