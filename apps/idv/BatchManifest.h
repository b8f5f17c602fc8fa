// The study list of `idv batch`: one study per line, a DICOM folder (or DICOMDIR) or
// `pacs:<StudyInstanceUID>` to retrieve from the PACS node first; `#` starts a comment. Each
// study gets a key (its path as written with / as _, or its UID) that names its output folder, so a
// run resumes where it stopped and a cluster's array job writes each study apart.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace idv::cli {

struct BatchStudy {
  int line = 0;          ///< 1-based line in the manifest
  std::string text;      ///< the line as written (trimmed)
  std::string key;       ///< output folder name: [A-Za-z0-9._-] only
  std::string folder;    ///< a DICOM folder, or empty
  std::string pacs_uid;  ///< a study to retrieve, or empty
};

/// Reads the manifest; InputError naming the file and line for a line that is neither, or for
/// two lines with the same key. Relative folders are relative to the manifest.
std::vector<BatchStudy> readBatchManifest(const std::filesystem::path& file);

}  // namespace idv::cli
