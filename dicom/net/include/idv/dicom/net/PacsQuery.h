// Verification (C-ECHO) and query (C-FIND, study root) against a PACS node: the studies that
// match the reader's keys, each with its series, grouped by patient -- what a query dialog or
// `idv pacs find --json` lists, with the UIDs a retrieval asks for.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "idv/core/Progress.h"
#include "idv/dicom/net/PacsNode.h"

namespace idv::dicom::net {

/// C-ECHO; PacsError naming the node and the reason when it does not answer as it should.
void echo(const PacsNode& node);

/// What to look for; empty keys match everything. Names take DICOM wildcards (DOE*), dates are
/// YYYYMMDD (either end may be open), modality matches the series (CT, MR, ...).
struct QueryKeys {
  std::string patient_id;
  std::string patient_name;
  std::string date_from;
  std::string date_to;
  std::string modality;
  std::string study_uid;
};

struct SeriesMatch {
  std::string uid;
  std::string modality;
  std::string description;
  int number = 0;
  int instances = 0;  ///< as the PACS counts them (0 when it does not say)
};

struct StudyMatch {
  std::string uid;
  std::string date;  ///< YYYYMMDD
  std::string description;
  std::string accession;
  int instances = 0;
  std::vector<SeriesMatch> series;  ///< those matching the modality key
};

struct PatientMatch {
  std::string id;
  std::string name;
  std::string birth_date;
  std::vector<StudyMatch> studies;
};

/// The matching patients, studies and series, on one association (a study-level C-FIND, then a
/// series-level C-FIND per study); InputError for malformed keys, PacsError for the node.
std::vector<PatientMatch> find(const PacsNode& node, const QueryKeys& keys,
                               ProgressDelegate* progress = nullptr);

/// {"patients": [{"id", "name", "birth_date", "studies": [{"uid", "date", "description",
/// "accession", "instances", "series": [{"uid", "modality", "number", "description",
/// "instances"}]}]}]}
nlohmann::json toJson(const std::vector<PatientMatch>& patients);

}  // namespace idv::dicom::net
