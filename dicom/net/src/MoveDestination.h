// idv's storage SCP for one C-MOVE: listens on the configured port (opened before the move is
// asked for, closed when it ends), accepts the storage classes idv reads from the PACS's AE
// title only, and writes each instance as <SOPInstanceUID>.dcm into the retrieval's folder.
#pragma once

#include <atomic>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmnet/dstorscp.h>

#include "idv/dicom/net/PacsNode.h"

namespace idv::dicom::net {

class MoveDestination : private DcmStorageSCP {
 public:
  /// Opens the port (PacsError naming it when it cannot) and starts accepting in a thread.
  MoveDestination(const PacsNode& node, int port, const std::filesystem::path& folder);
  MoveDestination(const MoveDestination&) = delete;
  MoveDestination& operator=(const MoveDestination&) = delete;
  /// Stops accepting (after the association in progress, if any) and closes the port.
  ~MoveDestination() override;

  [[nodiscard]] int stored() const { return stored_.load(); }
  /// The first instance refused (a bad UID, a file that could not be written), or empty.
  [[nodiscard]] std::string refused() const;

 private:
  OFBool stopAfterConnectionTimeout() override;
  OFCondition generateSTORERequestFilename(const T_DIMSE_C_StoreRQ& request,
                                           OFString& filename) override;
  void notifyInstanceStored(const OFString& filename, const OFString& sop_class,
                            const OFString& sop_instance, DcmDataset* dataset) const override;
  OFBool checkCallingAETitleAccepted(const OFString& calling_ae) override;

  std::string peer_aet_;
  std::filesystem::path folder_;
  std::atomic<bool> stop_{false};
  mutable std::atomic<int> stored_{0};
  mutable std::mutex mutex_;
  std::string refused_;
  std::thread thread_;
};

}  // namespace idv::dicom::net
