// C-STORE of DICOM files to a PACS node: idv's report objects (its SR and SEG) or any series,
// on one association with a presentation context per SOP class and transfer syntax found in
// the files. Every file is read and checked before anything is sent.
#pragma once

#include <filesystem>
#include <vector>

#include "idv/core/Progress.h"
#include "idv/dicom/net/PacsNode.h"

namespace idv::dicom::net {

struct StoreResult {
  int sent = 0;
  int skipped = 0;  ///< files in the folders given that are not DICOM (a report's HTML, PNGs)
};

/// Sends the files, and the DICOM files in the folders given (recursively; hidden ones and
/// files that are not DICOM skipped and counted). InputError naming a file given by name that
/// is not DICOM, or when there is nothing to send; PacsError naming the node and the file the
/// PACS refused, with its status; Cancelled when the progress delegate asks (between files).
StoreResult store(const PacsNode& node, const std::vector<std::filesystem::path>& files,
                  ProgressDelegate* progress = nullptr);

}  // namespace idv::dicom::net
