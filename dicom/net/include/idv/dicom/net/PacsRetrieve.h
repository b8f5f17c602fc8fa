// Retrieval of a study or a series from a PACS node into a local dataset folder, by C-GET (on
// idv's own association) or by C-MOVE (the PACS sends to idv's storage SCP, which listens on the
// configured port for this retrieval only). Each series lands complete in DIR/<SeriesUID>/ as
// <SOPInstanceUID>.dcm files: instances arrive in a hidden folder beside it and are moved in
// only when the retrieval has ended well, so a failed or cancelled one leaves nothing.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "idv/core/Progress.h"
#include "idv/dicom/net/PacsNode.h"

namespace idv::dicom::net {

/// True for a DICOM UID that is safe as a file or folder name (1-64 digits and dots): what a UID
/// from the network or a list must be before it names anything on disk.
bool isUid(const std::string& s);

struct RetrieveRequest {
  std::string study_uid;   ///< the study, or the series' study (optional with a series)
  std::string series_uid;  ///< empty: the whole study
};

enum class RetrieveMethod { Get, Move };

struct RetrieveOptions {
  RetrieveMethod method = RetrieveMethod::Get;
  std::optional<int> storage_port;  ///< where idv's storage SCP listens (C-MOVE only)
};

struct RetrievedSeries {
  std::string uid;
  std::filesystem::path folder;
  int instances = 0;
};

struct RetrieveResult {
  std::vector<RetrievedSeries> series;
  int instances = 0;
};

/// Retrieves into `out` (created when missing); a series already there is replaced by the one
/// retrieved. C-MOVE from a TLS node is refused (idv's storage SCP listens without TLS: C-GET
/// runs on the TLS association). PacsError naming the node for what the network or the PACS refused
/// (the count of failed sub-operations among them), InputError for a bad request or folder,
/// Cancelled when the progress delegate asks; in every failure nothing of this retrieval stays in
/// `out`.
RetrieveResult retrieve(const PacsNode& node, const RetrieveRequest& request,
                        const std::filesystem::path& out, const RetrieveOptions& options = {},
                        ProgressDelegate* progress = nullptr);

}  // namespace idv::dicom::net
