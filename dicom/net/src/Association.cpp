#include "Association.h"

#include <cstdio>
#include <exception>
#include <filesystem>
#include <mutex>

#include <dcmtk/dcmdata/dcuid.h>
#include <dcmtk/dcmnet/diutil.h>
#include <dcmtk/dcmtls/tlslayer.h>
#include <dcmtk/oflog/oflog.h>

namespace idv::dicom::net {

OFList<OFString> uncompressedSyntaxes() {
  OFList<OFString> ts;
  ts.push_back(UID_LittleEndianExplicitTransferSyntax);
  ts.push_back(UID_LittleEndianImplicitTransferSyntax);
  return ts;
}

OFList<OFString> readableSyntaxes() {
  OFList<OFString> ts = uncompressedSyntaxes();
  for (const char* uid :
       {UID_JPEGProcess1TransferSyntax, UID_JPEGProcess14SV1TransferSyntax,
        UID_JPEGProcess14TransferSyntax, UID_JPEGLSLosslessTransferSyntax,
        UID_JPEGLSLossyTransferSyntax, UID_RLELosslessTransferSyntax,
        UID_DeflatedExplicitVRLittleEndianTransferSyntax, UID_BigEndianExplicitTransferSyntax}) {
    ts.push_back(uid);
  }
  return ts;
}

std::vector<std::string> acceptedStorageClasses() {
  std::vector<std::string> c;
  const auto add = [&](const char* uid) {
    for (const auto& have : c) {
      if (have == uid) {
        return;
      }
    }
    c.emplace_back(uid);
  };
  for (const char* uid : {UID_CTImageStorage, UID_MRImageStorage, UID_EnhancedCTImageStorage,
                          UID_EnhancedMRImageStorage, UID_SegmentationStorage,
                          UID_ComprehensiveSRStorage, UID_EnhancedSRStorage, UID_BasicTextSRStorage,
                          UID_RTStructureSetStorage, UID_SecondaryCaptureImageStorage}) {
    add(uid);
  }
  for (int i = 0; i < numberOfDcmShortSCUStorageSOPClassUIDs && c.size() < 110; ++i) {
    add(dcmShortSCUStorageSOPClassUIDs[i]);
  }
  return c;
}

namespace {

/// DCMTK's own log says what idv reports itself through its errors (naming the node).
void quietDcmtkLog() {
  static std::once_flag once;
  std::call_once(once, [] { OFLog::configure(OFLogger::FATAL_LOG_LEVEL); });
}

std::string reason(const PacsNode& node, const OFCondition& c) {
  std::string text = c.text();
  if (c == DUL_ASSOCIATIONREJECTED) {
    return "association rejected (does the PACS know AE title " + node.called_aet +
           " and accept calls from " + node.calling_aet + "?)";
  }
  if (text.find("Connection refused") != std::string::npos) {
    return "nothing listens at " + node.host + ":" + std::to_string(node.port) +
           " (connection refused)";
  }
  if (c == DUL_READTIMEOUT || c == DIMSE_NODATAAVAILABLE ||
      text.find("imeout") != std::string::npos) {
    return "no answer within " + std::to_string(node.timeout_s) + " s";
  }
  if (c == DUL_PEERABORTEDASSOCIATION || c == DUL_NETWORKCLOSED) {
    return "the PACS closed the connection (" + text + ")";
  }
  return text;
}

}  // namespace

void fail(const PacsNode& node, const std::string& step, const std::string& why) {
  throw PacsError(node.label() + ": " + step + ": " + why);
}

void fail(const PacsNode& node, const std::string& step, const OFCondition& c) {
  fail(node, step, reason(node, c));
}

Association::Association(Scu& scu, const PacsNode& node) : scu_(scu), node_(node) {
  quietDcmtkLog();
  scu_.setAETitle(node.calling_aet.c_str());
  scu_.setPeerAETitle(node.called_aet.c_str());
  scu_.setPeerHostName(node.host.c_str());
  scu_.setPeerPort(static_cast<Uint16>(node.port));
  scu_.setConnectionTimeout(node.timeout_s);
  scu_.setACSETimeout(static_cast<Uint32>(node.timeout_s));
  scu_.setDIMSETimeout(static_cast<Uint32>(node.timeout_s));
  scu_.setDIMSEBlockingMode(DIMSE_NONBLOCKING);
  if (node.tls) {
    for (const auto& f : {node.tls->trusted_ca, node.tls->certificate, node.tls->private_key}) {
      if (!f.empty() && !std::filesystem::is_regular_file(f)) {
        fail(node, "TLS", "cannot read " + f.string());
      }
    }
    auto tls = std::make_unique<DcmTLSTransportLayer>(NET_REQUESTOR, nullptr, OFTrue);
    if (tls->setTLSProfile(TSP_Profile_BCP195).bad() || tls->activateCipherSuites().bad()) {
      fail(node, "TLS", "the BCP 195 profile is not available");
    }
    if (tls->addTrustedCertificateFile(node.tls->trusted_ca.c_str(), DCF_Filetype_PEM).bad()) {
      fail(node, "TLS", node.tls->trusted_ca.string() + " is not a PEM certificate");
    }
    if (!node.tls->certificate.empty()) {
      if (tls->setPrivateKeyFile(node.tls->private_key.c_str(), DCF_Filetype_PEM).bad() ||
          tls->setCertificateFile(node.tls->certificate.c_str(), DCF_Filetype_PEM).bad() ||
          !tls->checkPrivateKeyMatchesCertificate()) {
        fail(node, "TLS",
             node.tls->certificate.string() + " and " + node.tls->private_key.string() +
                 " are not a matching PEM certificate and key");
      }
    }
    tls->setCertificateVerification(DCV_requireCertificate);
    tls_ = std::move(tls);
  }
  if (const OFCondition c = scu_.initNetwork(); c.bad()) {
    fail(node, "network", c);
  }
  if (tls_) {  // on the network initNetwork made
    if (const OFCondition c = scu_.useSecureConnection(tls_.get()); c.bad()) {
      fail(node, "TLS", c);
    }
  }
  if (const OFCondition c = scu_.negotiateAssociation(); c.bad()) {
    fail(node, "association", c);
  }
  open_ = true;
}

Association::~Association() {
  if (!open_) {
    return;
  }
  if (std::uncaught_exceptions() > 0) {
    abort();
  } else {
    release();
  }
}

T_ASC_PresentationContextID Association::context(const std::string& abstract_syntax,
                                                 const std::string& what) const {
  const T_ASC_PresentationContextID id = scu_.findAnyPresentationContextID(abstract_syntax, "");
  if (id == 0) {
    fail(node_, what,
         "the PACS accepted no presentation context for " +
             std::string(dcmFindNameOfUID(abstract_syntax.c_str(), "this SOP class")));
  }
  return id;
}

void Association::release() {
  if (open_) {
    open_ = false;
    (void)scu_.releaseAssociation();
  }
}

void Association::abort() {
  if (open_) {
    open_ = false;
    (void)scu_.abortAssociation();
  }
}

void findEach(Scu& scu, const Association& a, DcmDataset& keys, const std::string& step,
              const std::function<void(DcmDataset&)>& each) {
  const T_ASC_PresentationContextID id =
      a.context(UID_FINDStudyRootQueryRetrieveInformationModel, step);
  OFList<QRResponse*> responses;
  const OFCondition c = scu.sendFINDRequest(id, &keys, &responses);
  const std::vector<std::unique_ptr<QRResponse>> owned(responses.begin(), responses.end());
  if (c.bad()) {
    fail(a.node(), step, c);
  }
  for (const auto& r : owned) {
    if (r->m_dataset != nullptr && DICOM_PENDING_STATUS(r->m_status)) {
      each(*r->m_dataset);
    } else if (r->m_status != STATUS_Success && !DICOM_PENDING_STATUS(r->m_status)) {
      char hex[16];
      std::snprintf(hex, sizeof hex, "0x%04X", r->m_status);
      fail(a.node(), step, std::string("the PACS answered status ") + hex);
    }
  }
}

}  // namespace idv::dicom::net
