// A real PACS for the network tests: Orthanc (Debian's `orthanc`) started on 127.0.0.1 with its
// own temporary configuration and storage, on free ports, and stopped with the object. Seeded
// and inspected through its REST API (curl), so the tests check what Orthanc holds, not what
// idv believes it sent.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <sys/types.h>

#include <nlohmann/json.hpp>

namespace idv::test {

/// A TCP port on 127.0.0.1 free at the time of the call.
int freePort();

class OrthancServer {
 public:
  /// True when the Orthanc binary is installed (the tests skip with a message otherwise).
  static bool available();

  struct Options {
    std::string aet = "ORTHANC";
    /// The AE title Orthanc knows as a modality (C-FIND/GET/MOVE allowed), and the port its
    /// C-MOVE sends to; 0: none configured (then only C-ECHO and C-STORE are open to all).
    std::string modality_aet = "IDV";
    int modality_port = 0;
    /// DICOM TLS only (DicomTlsEnabled): Orthanc's certificate and key, and the client
    /// certificate it trusts (and requires); PEM files.
    std::filesystem::path tls_certificate;
    std::filesystem::path tls_private_key;
    std::filesystem::path tls_trusted_client;
    /// Lua scripts Orthanc loads, in order (its routing: deploy/orthanc/).
    std::vector<std::filesystem::path> lua_scripts;
  };
  /// Starts Orthanc and waits (up to 30 s) until its REST API answers; throws otherwise.
  explicit OrthancServer(const Options& options);
  /// ORTHANC, knowing idv as the modality IDV whose C-MOVE destination is `modality_port`.
  explicit OrthancServer(int modality_port) : OrthancServer(withModality(modality_port)) {}
  OrthancServer(const OrthancServer&) = delete;
  OrthancServer& operator=(const OrthancServer&) = delete;
  ~OrthancServer();

  [[nodiscard]] int dicomPort() const { return dicom_port_; }
  [[nodiscard]] const std::string& aet() const { return aet_; }
  /// "AET@127.0.0.1:PORT"
  [[nodiscard]] std::string node() const;

  /// POSTs every file of a folder (recursively) to /instances; returns how many it took.
  int upload(const std::filesystem::path& folder) const;
  /// GET of a REST path ("/series?expand"), parsed.
  [[nodiscard]] nlohmann::json get(const std::string& path) const;

 private:
  static Options withModality(int port) {
    Options o;
    o.modality_port = port;
    return o;
  }
  std::filesystem::path dir_;
  std::string aet_;
  int dicom_port_ = 0;
  int http_port_ = 0;
  pid_t pid_ = -1;
};

}  // namespace idv::test
