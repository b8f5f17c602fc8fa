// Private helpers shared by the DCMTK-based readers and writers of this module.
#pragma once

#include <string>

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dctk.h>

namespace idv::dicom::detail {

/// Throws InputError("<what>: <condition text>") when `c` is bad.
void check(const OFCondition& c, const std::string& what);

/// Makes sure DCMTK's data dictionary is loaded; throws with a clear message when not.
void requireDictionary();

/// Decimal string for DS values: up to 16 characters, as DICOM allows.
std::string formatDS(double v);

void putString(DcmItem& item, const DcmTagKey& tag, const std::string& value);

}  // namespace idv::dicom::detail
