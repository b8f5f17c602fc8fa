#include "idv/dicom/net/PacsRetrieve.h"

#include <algorithm>
#include <cstdio>
#include <memory>

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcfilefo.h>
#include <dcmtk/dcmdata/dcuid.h>
#include <dcmtk/dcmnet/scu.h>

#include "Association.h"
#include "MoveDestination.h"
#include "RetrievalFolder.h"
#include "idv/core/Errors.h"

namespace idv::dicom::net {

namespace {

/// Progress and cancel between instances: the fraction done from the PACS's own counts (its
/// pending responses), else from the instance count a C-FIND gave before.
class RetrieveProgress {
 public:
  RetrieveProgress(ProgressDelegate* delegate, int expected)
      : delegate_(delegate), expected_(expected) {}
  /// False when the reader asked to stop.
  bool report(int done, int remaining) {
    if (delegate_ == nullptr) {
      return true;
    }
    const int total = remaining > 0 ? done + remaining : std::max(expected_, done);
    return delegate_->update(total > 0 ? static_cast<double>(done) / total : 0.0);
  }

 private:
  ProgressDelegate* delegate_;
  int expected_;
};

/// C-GET's other half: the C-STORE sub-operations arrive on our association, each written at
/// once as <SOPInstanceUID>.dcm (its UID checked: never a path from the network).
class GetScu final : public Scu {
 public:
  GetScu(std::filesystem::path folder, RetrieveProgress& progress)
      : folder_(std::move(folder)), progress_(progress) {}

  int received = 0;
  int remaining = 0;
  int failed = 0;
  Uint16 final_status = STATUS_Success;
  bool cancelled = false;
  std::string refused;

  OFCondition handleSTORERequest(const T_ASC_PresentationContextID /*presID*/, DcmDataset* incoming,
                                 OFBool& continue_session, Uint16& status) override {
    const std::unique_ptr<DcmDataset> owned(incoming);
    OFString sop;
    if (incoming == nullptr || incoming->findAndGetOFString(DCM_SOPInstanceUID, sop).bad() ||
        !isUid(sop.c_str())) {
      status = STATUS_STORE_Error_CannotUnderstand;
      refused = refused.empty() ? "an instance without a usable SOP Instance UID" : refused;
      return EC_Normal;
    }
    DcmFileFormat file(incoming);
    const E_TransferSyntax xfer = incoming->getOriginalXfer();
    const std::filesystem::path f = folder_ / (std::string(sop.c_str()) + ".dcm");
    if (file.saveFile(f.c_str(), xfer).bad()) {
      status = STATUS_STORE_Refused_OutOfResources;
      refused = refused.empty() ? f.string() + " could not be written" : refused;
      continue_session = OFFalse;
      return EC_Normal;
    }
    status = STATUS_Success;
    ++received;
    if (!progress_.report(received, remaining > 0 ? remaining - 1 : 0)) {
      cancelled = true;
      continue_session = OFFalse;
    }
    return EC_Normal;
  }

  OFCondition handleCGETResponse(const T_ASC_PresentationContextID presID,
                                 RetrieveResponse* response, OFBool& continue_session) override {
    if (response != nullptr) {
      remaining = response->m_numberOfRemainingSubops;
      failed = std::max<int>(failed, response->m_numberOfFailedSubops);
      final_status = response->m_status;
    }
    return DcmSCU::handleCGETResponse(presID, response, continue_session);
  }

 private:
  std::filesystem::path folder_;
  RetrieveProgress& progress_;
};

/// C-MOVE's requester: follows the PACS's pending responses for progress and cancel.
class MoveScu final : public Scu {
 public:
  explicit MoveScu(RetrieveProgress& progress) : progress_(progress) {}
  int failed = 0;
  Uint16 final_status = STATUS_Success;
  bool cancelled = false;

  OFCondition handleMOVEResponse(const T_ASC_PresentationContextID presID,
                                 RetrieveResponse* response, OFBool& wait_for_next) override {
    const OFCondition c = DcmSCU::handleMOVEResponse(presID, response, wait_for_next);
    if (response != nullptr) {
      failed = std::max<int>(failed, response->m_numberOfFailedSubops);
      final_status = response->m_status;
      if (!progress_.report(response->m_numberOfCompletedSubops,
                            response->m_numberOfRemainingSubops)) {
        cancelled = true;
        wait_for_next = OFFalse;
      }
    }
    return c;
  }

 private:
  RetrieveProgress& progress_;
};

void checkRequest(const RetrieveRequest& r) {
  if (r.study_uid.empty() && r.series_uid.empty()) {
    throw InputError("retrieve: give a study UID or a series UID");
  }
  for (const std::string* uid : {&r.study_uid, &r.series_uid}) {
    if (!uid->empty() && !isUid(*uid)) {
      throw InputError("retrieve: '" + *uid + "' is not a UID");
    }
  }
}

/// The study of a series given alone, and the instance count of what is asked for (0 when the
/// PACS does not say): a C-FIND on the retrieval's own association.
int countAndComplete(Scu& scu, const Association& a, RetrieveRequest& r) {
  DcmDataset keys;
  const bool series = !r.series_uid.empty();
  keys.putAndInsertString(DCM_QueryRetrieveLevel, series ? "SERIES" : "STUDY");
  keys.putAndInsertString(DCM_StudyInstanceUID, r.study_uid.c_str());
  if (series) {
    keys.putAndInsertString(DCM_SeriesInstanceUID, r.series_uid.c_str());
  }
  keys.putAndInsertString(
      series ? DCM_NumberOfSeriesRelatedInstances : DCM_NumberOfStudyRelatedInstances, "");
  int count = 0;
  bool found = false;
  findEach(scu, a, keys, "C-FIND", [&](DcmDataset& d) {
    found = true;
    OFString v;
    if (r.study_uid.empty() && d.findAndGetOFString(DCM_StudyInstanceUID, v).good()) {
      r.study_uid = v.c_str();
    }
    Sint32 n = 0;
    if (d.findAndGetSint32(
             series ? DCM_NumberOfSeriesRelatedInstances : DCM_NumberOfStudyRelatedInstances, n)
            .good()) {
      count += n;
    }
  });
  if (!found) {
    fail(a.node(), "retrieve",
         std::string("no ") + (series ? "series " + r.series_uid : "study " + r.study_uid) +
             " on the PACS");
  }
  return count;
}

void fillIdentifier(DcmDataset& id, const RetrieveRequest& r) {
  const bool series = !r.series_uid.empty();
  id.putAndInsertString(DCM_QueryRetrieveLevel, series ? "SERIES" : "STUDY");
  id.putAndInsertString(DCM_StudyInstanceUID, r.study_uid.c_str());
  if (series) {
    id.putAndInsertString(DCM_SeriesInstanceUID, r.series_uid.c_str());
  }
}

/// The final status of a retrieval in words, or empty when it succeeded.
std::string statusProblem(Uint16 status, const PacsNode& node) {
  if (status == STATUS_Success || DICOM_PENDING_STATUS(status)) {
    return {};
  }
  char hex[8];
  std::snprintf(hex, sizeof hex, "%04X", status);
  std::string s = std::string("the PACS ended with status 0x") + hex;
  if (status == STATUS_MOVE_Refused_MoveDestinationUnknown) {
    s += " (move destination unknown: the PACS has no AE title " + node.calling_aet + ")";
  } else if (status == STATUS_MOVE_Refused_OutOfResourcesNumberOfMatches ||
             status == STATUS_MOVE_Refused_OutOfResourcesSubOperations) {
    s += " (out of resources)";
  } else if (status == STATUS_MOVE_Cancel_SubOperationsTerminatedDueToCancelIndication) {
    s += " (cancelled)";
  }
  return s;
}

std::string failedSubops(int n) {
  return std::to_string(n) + " instance" + (n == 1 ? "" : "s") + " not sent by the PACS";
}

}  // namespace

RetrieveResult retrieve(const PacsNode& node, const RetrieveRequest& request,
                        const std::filesystem::path& out, const RetrieveOptions& options,
                        ProgressDelegate* progress) {
  checkRequest(request);
  if (options.method == RetrieveMethod::Move && node.tls) {
    // The PACS would send the instances to idv's storage SCP, which listens without TLS.
    throw InputError("retrieve by C-MOVE from " + node.label() +
                     ": the node asks for TLS and idv's storage SCP listens without it; "
                     "retrieve by C-GET (on the TLS association)");
  }
  if (options.method == RetrieveMethod::Move && !options.storage_port) {
    throw InputError(
        "retrieve by C-MOVE: idv's storage port is not configured (--port or "
        "\"storage_port\" in pacs.json)");
  }
  RetrieveRequest r = request;
  ProgressScope scope(progress, "Retrieving from " + node.label());
  RetrievalFolder folder(out);
  RetrieveProgress bar(progress, 0);

  if (options.method == RetrieveMethod::Get) {
    GetScu scu(folder.incoming(), bar);
    scu.addPresentationContext(UID_FINDStudyRootQueryRetrieveInformationModel,
                               uncompressedSyntaxes());
    scu.addPresentationContext(UID_GETStudyRootQueryRetrieveInformationModel,
                               uncompressedSyntaxes());
    for (const std::string& uid : acceptedStorageClasses()) {
      scu.addPresentationContext(uid.c_str(), readableSyntaxes(), ASC_SC_ROLE_SCP);
    }
    Association a(scu, node);
    bar = RetrieveProgress(progress, countAndComplete(scu, a, r));
    DcmDataset id;
    fillIdentifier(id, r);
    OFList<RetrieveResponse*> responses;
    const OFCondition c = scu.sendCGETRequest(
        a.context(UID_GETStudyRootQueryRetrieveInformationModel, "C-GET"), &id, &responses);
    for (RetrieveResponse* p : responses) {
      delete p;
    }
    if (scu.cancelled) {
      a.abort();
      throw Cancelled();
    }
    if (!scu.refused.empty()) {
      a.abort();
      fail(node, "C-GET", "refused " + scu.refused);
    }
    if (c.bad()) {
      fail(node, "C-GET", c);
    }
    if (scu.failed > 0) {
      fail(node, "C-GET", failedSubops(scu.failed));
    }
    if (const std::string p = statusProblem(scu.final_status, node); !p.empty()) {
      fail(node, "C-GET", p);
    }
    if (scu.received == 0) {
      fail(node, "C-GET", "the PACS sent no instance");
    }
    a.release();
    return folder.commit();
  }

  auto destination =
      std::make_unique<MoveDestination>(node, *options.storage_port, folder.incoming());
  MoveScu scu(bar);
  scu.addPresentationContext(UID_FINDStudyRootQueryRetrieveInformationModel,
                             uncompressedSyntaxes());
  scu.addPresentationContext(UID_MOVEStudyRootQueryRetrieveInformationModel,
                             uncompressedSyntaxes());
  Association a(scu, node);
  bar = RetrieveProgress(progress, countAndComplete(scu, a, r));
  DcmDataset id;
  fillIdentifier(id, r);
  OFList<RetrieveResponse*> responses;
  const OFCondition c =
      scu.sendMOVERequest(a.context(UID_MOVEStudyRootQueryRetrieveInformationModel, "C-MOVE"),
                          node.calling_aet.c_str(), &id, &responses);
  for (RetrieveResponse* p : responses) {
    delete p;
  }
  if (scu.cancelled) {
    a.abort();
    throw Cancelled();
  }
  if (c.bad()) {
    fail(node, "C-MOVE", c);
  }
  a.release();
  const int stored = destination->stored();
  const std::string refused = destination->refused();
  destination.reset();  // the port closes; every instance sent has been written
  if (!refused.empty()) {
    fail(node, "C-MOVE", "refused " + refused);
  }
  if (scu.failed > 0) {
    fail(node, "C-MOVE",
         failedSubops(scu.failed) + " (does the PACS know AE title " + node.calling_aet +
             " at this host and port " + std::to_string(*options.storage_port) + "?)");
  }
  if (const std::string p = statusProblem(scu.final_status, node); !p.empty()) {
    fail(node, "C-MOVE", p);
  }
  if (stored == 0) {
    fail(node, "C-MOVE", "the PACS sent no instance");
  }
  return folder.commit();
}

}  // namespace idv::dicom::net
