#include "DcmtkSupport.h"

#include <cmath>
#include <cstdio>

#include <dcmtk/dcmdata/dcdict.h>
#include <dcmtk/oflog/oflog.h>

#include <mutex>

#include "idv/core/Errors.h"

namespace idv::dicom::detail {

void check(const OFCondition& c, const std::string& what) {
  if (c.bad()) {
    throw InputError(what + ": " + c.text());
  }
}

void requireDictionary() {
  // DCMTK logs warnings to the console by default; we report problems through exceptions and
  // warnings that travel with the data, so only DCMTK's errors reach the terminal.
  static std::once_flag quiet;
  std::call_once(quiet, [] { OFLog::configure(OFLogger::ERROR_LOG_LEVEL); });
  if (!dcmDataDict.isDictionaryLoaded()) {
    throw InputError(
        "DCMTK data dictionary is not loaded (install libdcmtk's dicom.dic or set DCMDICTPATH)");
  }
}

std::string formatDS(double v) {
  // Shortest representation that fits the 16-byte DS limit.
  char buf[32];
  for (int prec = 10; prec >= 1; --prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, v);
    if (std::string(buf).size() <= 16) {
      break;
    }
  }
  std::string s(buf);
  if (s == "-0") {
    s = "0";
  }
  return s;
}

void putString(DcmItem& item, const DcmTagKey& tag, const std::string& value) {
  check(item.putAndInsertString(tag, value.c_str()),
        std::string("cannot set ") + DcmTag(tag).getTagName());
}

}  // namespace idv::dicom::detail
