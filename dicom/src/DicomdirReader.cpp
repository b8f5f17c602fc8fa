#include "DicomdirReader.h"

#include <algorithm>
#include <cctype>
#include <set>

#include <dcmtk/dcmdata/dcdicdir.h>

#include "DcmtkGuard.h"
#include "DcmtkSupport.h"
#include "idv/core/Errors.h"

namespace idv::dicom::detail {

namespace fs = std::filesystem;

namespace {

constexpr int kMaxDepth = 16;  // directory files within directory files

std::string upper(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return s;
}

/// `base` joined with the components of a File ID ("DIR\\SUB\\FILE"); components that exist
/// only in another letter case are matched. Empty when there is no such file.
fs::path resolveFileId(const fs::path& base, const std::string& id) {
  std::vector<std::string> parts(1);
  for (char c : id) {
    if (c == '\\' || c == '/') {
      parts.emplace_back();
    } else if (c != ' ') {
      parts.back().push_back(c);
    }
  }
  fs::path p = base;
  std::error_code ec;
  for (const std::string& part : parts) {
    if (part.empty()) {
      continue;
    }
    if (fs::exists(p / part, ec)) {
      p /= part;
      continue;
    }
    fs::path match;
    for (const auto& e : fs::directory_iterator(p, ec)) {
      if (upper(e.path().filename().string()) == upper(part)) {
        match = e.path();
        break;
      }
    }
    if (match.empty()) {
      return {};
    }
    p = match;
  }
  return fs::is_regular_file(p, ec) ? p : fs::path();
}

/// Whether `file`'s meta header names the Media Storage Directory SOP class.
bool isDirectoryFile(const fs::path& file) {
  DcmFileFormat ff;
  if (ff.loadFile(file.c_str(), EXS_Unknown, EGL_noChange, DCM_MaxReadLength, ERM_metaOnly).bad()) {
    return false;
  }
  OFString sop;
  ff.getMetaInfo()->findAndGetOFString(DCM_MediaStorageSOPClassUID, sop);
  return sop == UID_MediaStorageDirectoryStorage;
}

class Walker {
 public:
  explicit Walker(const fs::path& root) : rootBase_(root.parent_path()) {}

  void read(const fs::path& dicomdir, int depth, bool isRoot) {
    std::error_code ec;
    const fs::path canonical = fs::weakly_canonical(dicomdir, ec);
    if (!seen_.insert(canonical.string()).second) {
      listing.warnings.push_back(dicomdir.string() +
                                 ": directory file already read (the records form a cycle); "
                                 "not followed again");
      return;
    }
    if (depth > kMaxDepth) {
      listing.warnings.push_back(dicomdir.string() + ": directory files nested deeper than " +
                                 std::to_string(kMaxDepth) + "; not followed");
      return;
    }
    DcmDicomDir dir(dicomdir.c_str());
    if (dir.error().bad()) {
      const std::string msg =
          dicomdir.string() + ": not a readable DICOMDIR: " + std::string(dir.error().text());
      if (isRoot) {
        throw InputError(msg);
      }
      listing.warnings.push_back(msg + "; skipped");
      return;
    }
    listing.directory_files.push_back(dicomdir);
    const fs::path ownBase = dicomdir.parent_path();
    std::vector<DcmDirectoryRecord*> stack{&dir.getRootRecord()};
    while (!stack.empty()) {
      DcmDirectoryRecord* rec = stack.back();
      stack.pop_back();
      OFString id;
      if (rec->findAndGetOFStringArray(DCM_ReferencedFileID, id).good() && !id.empty()) {
        follow(*rec, dicomdir, ownBase, id.c_str(), depth);
      }
      for (unsigned long i = rec->cardSub(); i > 0; --i) {
        stack.push_back(rec->getSub(i - 1));
      }
    }
  }

  DicomdirListing listing;

 private:
  void follow(DcmDirectoryRecord& rec, const fs::path& dicomdir, const fs::path& ownBase,
              const std::string& id, int depth) {
    fs::path file = resolveFileId(ownBase, id);
    if (file.empty() && ownBase != rootBase_) {
      file = resolveFileId(rootBase_, id);
    }
    if (file.empty()) {
      listing.warnings.push_back(dicomdir.string() + ": record names missing file " +
                                 (ownBase / id).string());
      return;
    }
    OFString sop;
    const bool said = rec.findAndGetOFString(DCM_ReferencedSOPClassUIDInFile, sop).good();
    const bool directory = said ? sop == UID_MediaStorageDirectoryStorage
                                : guardDcmtk(file, [&] { return isDirectoryFile(file); });
    if (directory) {
      try {
        guardDcmtk(file, [&] { read(file, depth + 1, false); });
      } catch (const InputError& e) {
        listing.warnings.push_back(std::string(e.what()) + "; skipped");
      }
    } else {
      listing.files.push_back(file);
    }
  }

  fs::path rootBase_;
  std::set<std::string> seen_;
};

}  // namespace

DicomdirListing listDicomdir(const fs::path& dicomdir) {
  Walker w(dicomdir);
  guardDcmtk(dicomdir, [&] { w.read(dicomdir, 0, true); });
  return w.listing;
}

}  // namespace idv::dicom::detail
