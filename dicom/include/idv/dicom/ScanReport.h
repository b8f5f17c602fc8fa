// What `idv info` prints about a scan: the patient -> study -> series tree with each series'
// grid (size, spacing mm, origin and direction in LPS), phases and warnings, as text or JSON.
// Patient names and IDs are left out unless `keep_phi` is set.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "idv/dicom/Scanner.h"

namespace idv::dicom {

nlohmann::json scanToJson(const ScanResult& scan, bool keep_phi = false);
std::string scanToText(const ScanResult& scan, bool keep_phi = false);

}  // namespace idv::dicom
