#include "idv/dicom/net/PacsStore.h"

#include <cstdio>
#include <optional>
#include <set>
#include <string>
#include <utility>

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcfilefo.h>
#include <dcmtk/dcmdata/dcuid.h>
#include <dcmtk/dcmdata/dcxfer.h>
#include <dcmtk/dcmnet/scu.h>

#include "Association.h"
#include "idv/core/Errors.h"

namespace idv::dicom::net {

namespace fs = std::filesystem;

namespace {

struct Outgoing {
  fs::path file;
  std::string sop_class;
  std::string transfer_syntax;
};

/// The file's SOP class and transfer syntax; nothing when it is not a DICOM Part 10 file.
std::optional<Outgoing> inspect(const fs::path& f) {
  DcmFileFormat ff;
  if (ff.loadFileUntilTag(f.c_str(), EXS_Unknown, EGL_noChange, DCM_MaxReadLength, ERM_fileOnly,
                          DCM_PixelData)
          .bad()) {
    return std::nullopt;
  }
  OFString cls;
  OFString ts;
  ff.getMetaInfo()->findAndGetOFString(DCM_MediaStorageSOPClassUID, cls);
  ff.getMetaInfo()->findAndGetOFString(DCM_TransferSyntaxUID, ts);
  if (cls.empty() || ts.empty()) {
    throw InputError(f.string() + ": no SOP class or transfer syntax in its meta header");
  }
  return Outgoing{f, cls.c_str(), ts.c_str()};
}

}  // namespace

StoreResult store(const PacsNode& node, const std::vector<fs::path>& inputs,
                  ProgressDelegate* progress) {
  std::vector<Outgoing> files;
  StoreResult result;
  for (const fs::path& in : inputs) {
    if (fs::is_directory(in)) {
      for (auto it = fs::recursive_directory_iterator(in); it != fs::recursive_directory_iterator();
           ++it) {
        if (it->path().filename().string().front() == '.') {
          it.disable_recursion_pending();
          continue;
        }
        if (it->is_regular_file()) {
          if (auto o = inspect(it->path())) {
            files.push_back(*o);
          } else {
            ++result.skipped;
          }
        }
      }
    } else if (fs::is_regular_file(in)) {
      auto o = inspect(in);
      if (!o) {
        throw InputError(in.string() + ": not a DICOM file (Part 10)");
      }
      files.push_back(*o);
    } else {
      throw InputError(in.string() + ": no such file or folder");
    }
  }
  if (files.empty()) {
    throw InputError("send: no DICOM file to send" +
                     (result.skipped > 0
                          ? " (" + std::to_string(result.skipped) + " files that are not DICOM)"
                          : std::string()));
  }
  ProgressScope scope(progress, "Sending to " + node.label());
  Scu scu;
  std::set<std::pair<std::string, std::string>> proposed;
  for (const Outgoing& o : files) {
    if (proposed.insert({o.sop_class, o.transfer_syntax}).second) {
      OFList<OFString> ts;
      ts.push_back(o.transfer_syntax.c_str());
      if (o.transfer_syntax != UID_LittleEndianImplicitTransferSyntax) {
        ts.push_back(UID_LittleEndianImplicitTransferSyntax);  // a fallback DCMTK can convert to
      }
      scu.addPresentationContext(o.sop_class.c_str(), ts);
    }
  }
  scu.setDatasetConversionMode(OFTrue);
  Association a(scu, node);
  int& sent = result.sent;
  for (const Outgoing& o : files) {
    // The file's own transfer syntax, else any the PACS accepted for its class (DCMTK converts).
    T_ASC_PresentationContextID id =
        scu.findPresentationContextID(o.sop_class.c_str(), o.transfer_syntax.c_str());
    if (id == 0) {
      id = a.context(o.sop_class, "C-STORE of " + o.file.string());
    }
    Uint16 status = 0;
    if (const OFCondition c = scu.sendSTORERequest(id, o.file.c_str(), nullptr, status); c.bad()) {
      fail(node, "C-STORE of " + o.file.string(), c);
    }
    // Success, or a warning (coercion, elements discarded): stored either way.
    if (status != STATUS_Success && (status & 0xf000) != 0xb000) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "%04X", status);
      fail(node, "C-STORE of " + o.file.string(), std::string("refused with status 0x") + hex);
    }
    ++sent;
    scope.update(static_cast<double>(sent) / static_cast<double>(files.size()));
  }
  a.release();
  return result;
}

}  // namespace idv::dicom::net
