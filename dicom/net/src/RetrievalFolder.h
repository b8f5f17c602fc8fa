// Where a retrieval's instances arrive before they count: a hidden folder inside the dataset
// folder (so the final move is a rename on one file system), removed with everything in it
// unless commit() sorted its files into DIR/<SeriesUID>/.
#pragma once

#include <filesystem>
#include <string>

#include "idv/dicom/net/PacsRetrieve.h"

namespace idv::dicom::net {

class RetrievalFolder {
 public:
  explicit RetrievalFolder(const std::filesystem::path& out);
  RetrievalFolder(const RetrievalFolder&) = delete;
  RetrievalFolder& operator=(const RetrievalFolder&) = delete;
  ~RetrievalFolder();

  [[nodiscard]] const std::filesystem::path& incoming() const { return incoming_; }
  /// Sorts the received files by their Series Instance UID into out/<uid>/ (replacing a series
  /// folder of that UID); InputError naming a file that is not DICOM or has no usable UID.
  RetrieveResult commit();

 private:
  std::filesystem::path out_;
  std::filesystem::path incoming_;
};

}  // namespace idv::dicom::net
