// A DICOM peer (a PACS, or an archive such as Orthanc) and how idv reaches it: the peer's AE
// title, host and port, idv's own (calling) AE title, the timeout of every step in seconds, and
// TLS files when the node asks for TLS. Nodes come from the command line (AET@HOST:PORT) or from
// the user's pacs.json; nothing is contacted, and nothing listens, unless one is configured.
#pragma once

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace idv::dicom::net {

/// A network operation that failed; what() names the node (AET@HOST:PORT) and the problem.
class PacsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// TLS files (PEM) for a node that asks for TLS: the CA that signed the peer's certificate, and
/// our own certificate and key when the peer checks clients.
struct TlsFiles {
  std::filesystem::path trusted_ca;
  std::filesystem::path certificate;  ///< empty: no client certificate
  std::filesystem::path private_key;
};

struct PacsNode {
  std::string called_aet;          ///< the peer's AE title
  std::string host = "127.0.0.1";  ///< name or address
  int port = 104;
  std::string calling_aet = "IDV";  ///< ours
  int timeout_s = 10;               ///< TCP connect, association, and each DIMSE message
  std::optional<TlsFiles> tls;

  /// "AET@HOST:PORT", as messages name the node.
  [[nodiscard]] std::string label() const;
  /// Parses "AET@HOST:PORT"; InputError naming the text when it is not one (AE titles: 1-16
  /// characters of the DICOM default repertoire without backslash; port 1-65535).
  static PacsNode parse(const std::string& aet_at_host_port, const std::string& calling_aet);
};

/// Checks an AE title (1-16 printable characters, no backslash, not only spaces); InputError
/// naming what it is for otherwise.
void checkAeTitle(const std::string& aet, const std::string& what);

/// The user's PACS configuration (JSON):
///   {"aet": "IDV", "storage_port": 11112,
///    "nodes": {"pacs": {"aet": "ORTHANC", "host": "127.0.0.1", "port": 4242, "timeout_s": 10,
///                       "tls": {"ca": "ca.pem", "certificate": "me.pem", "key": "me.key"}}}}
/// "storage_port" is where idv's storage SCP listens during a C-MOVE, and only then; without
/// it nothing listens. Relative TLS paths are relative to the file.
struct PacsConfig {
  std::string calling_aet = "IDV";
  std::optional<int> storage_port;
  std::vector<std::pair<std::string, PacsNode>> nodes;  ///< (name, node), in file order

  /// $IDV_PACS_CONFIG, else $XDG_CONFIG_HOME/idv/pacs.json, else ~/.config/idv/pacs.json.
  static std::filesystem::path defaultPath();
  /// Reads a config file; InputError naming the file and the key for anything malformed.
  static PacsConfig readFile(const std::filesystem::path& file);
  /// The node of that name; InputError listing the names there are otherwise.
  [[nodiscard]] const PacsNode& node(const std::string& name) const;
};

}  // namespace idv::dicom::net
