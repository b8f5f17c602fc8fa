// The one place a DcmSCU is set up from a PacsNode: AE titles, host, port, the node's timeout
// for connect, association and DIMSE (non-blocking, so a silent peer times out), TLS when the
// node asks for it; and the one place DCMTK conditions become PacsErrors naming the node.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmnet/scu.h>

#include "idv/dicom/net/PacsNode.h"

namespace idv::dicom::net {

/// Transfer syntaxes idv proposes for queries and retrievals (explicit, then implicit little).
OFList<OFString> uncompressedSyntaxes();
/// Storage SOP classes idv accepts when it receives (C-GET, its C-MOVE destination): DCMTK's
/// short list of common image classes, plus segmentation, SR and RT structure sets.
std::vector<std::string> acceptedStorageClasses();
/// The transfer syntaxes idv can read (those it decodes: uncompressed, JPEG, JPEG-LS, RLE).
OFList<OFString> readableSyntaxes();

/// A PacsError: "AET@HOST:PORT: <step>: <the reason in words>".
[[noreturn]] void fail(const PacsNode& node, const std::string& step, const OFCondition& c);
[[noreturn]] void fail(const PacsNode& node, const std::string& step, const std::string& why);

/// DcmSCU with its TLS hook reachable (DcmSCU keeps useSecureConnection protected); every SCU
/// of idv's is one.
class Scu : public DcmSCU {
 public:
  using DcmSCU::useSecureConnection;
};

/// An open association on a configured SCU; released (or aborted, when unwinding or asked)
/// when it goes.
class Association {
 public:
  /// Configures `scu` for `node` (presentation contexts are the caller's, proposed before),
  /// connects and negotiates; PacsError naming the node when it cannot.
  Association(Scu& scu, const PacsNode& node);
  Association(const Association&) = delete;
  Association& operator=(const Association&) = delete;
  ~Association();

  /// The accepted presentation context for an abstract syntax; PacsError when the peer accepted
  /// none for it.
  T_ASC_PresentationContextID context(const std::string& abstract_syntax,
                                      const std::string& what) const;
  void release();
  void abort();
  [[nodiscard]] const PacsNode& node() const { return node_; }

 private:
  Scu& scu_;
  PacsNode node_;
  std::unique_ptr<DcmTransportLayer> tls_;
  bool open_ = false;
};

/// One study-root C-FIND on an open association: `each` sees every matching dataset; a failure
/// status or condition is a PacsError naming the node and `step`.
void findEach(Scu& scu, const Association& a, DcmDataset& keys, const std::string& step,
              const std::function<void(DcmDataset&)>& each);

}  // namespace idv::dicom::net
