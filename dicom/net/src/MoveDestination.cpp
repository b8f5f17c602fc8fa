#include "MoveDestination.h"

#include <dcmtk/dcmdata/dcuid.h>

#include "Association.h"
#include "RetrievalFolder.h"

namespace idv::dicom::net {

MoveDestination::MoveDestination(const PacsNode& node, int port,
                                 const std::filesystem::path& folder)
    : peer_aet_(node.called_aet), folder_(folder) {
  setAETitle(node.calling_aet.c_str());
  setPort(static_cast<Uint16>(port));
  setConnectionBlockingMode(DUL_NOBLOCK);
  setConnectionTimeout(1);  // how often the accept loop looks at stop_
  setACSETimeout(static_cast<Uint32>(node.timeout_s));
  setDIMSETimeout(static_cast<Uint32>(node.timeout_s));
  setDIMSEBlockingMode(DIMSE_NONBLOCKING);
  setOutputDirectory(folder.c_str());
  setDirectoryGenerationMode(DGM_NoSubdirectory);
  setFilenameGenerationMode(FGM_SOPInstanceUID);
  setFilenameExtension(".dcm");
  // (DcmSCP answers C-ECHO with a Verification context of its own; adding one again makes the
  // profile invalid.)
  for (const std::string& uid : acceptedStorageClasses()) {
    (void)addPresentationContext(uid.c_str(), readableSyntaxes());
  }
  if (const OFCondition c = openListenPort(); c.bad()) {
    throw PacsError("idv's storage SCP (AE title " + node.calling_aet + ", port " +
                    std::to_string(port) + "): cannot listen: " + c.text());
  }
  thread_ = std::thread([this] { (void)acceptAssociations(); });
}

MoveDestination::~MoveDestination() {
  stop_ = true;
  if (thread_.joinable()) {
    thread_.join();
  }
}

std::string MoveDestination::refused() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return refused_;
}

OFBool MoveDestination::stopAfterConnectionTimeout() {
  return stop_.load() ? OFTrue : OFFalse;
}

OFBool MoveDestination::checkCallingAETitleAccepted(const OFString& calling_ae) {
  return calling_ae == peer_aet_.c_str() ? OFTrue : OFFalse;
}

OFCondition MoveDestination::generateSTORERequestFilename(const T_DIMSE_C_StoreRQ& request,
                                                          OFString& filename) {
  const std::string uid = request.AffectedSOPInstanceUID;
  if (!isUid(uid)) {  // never a path from the network
    const std::lock_guard<std::mutex> lock(mutex_);
    if (refused_.empty()) {
      refused_ = "an instance with SOP Instance UID '" + uid + "' (not a UID)";
    }
    return EC_IllegalParameter;
  }
  filename = (folder_ / (uid + ".dcm")).c_str();
  return EC_Normal;
}

void MoveDestination::notifyInstanceStored(const OFString& /*filename*/,
                                           const OFString& /*sop_class*/,
                                           const OFString& /*sop_instance*/,
                                           DcmDataset* /*dataset*/) const {
  stored_.fetch_add(1);
}

}  // namespace idv::dicom::net
