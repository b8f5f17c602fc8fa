#include "OrthancServer.h"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <random>
#include <stdexcept>
#include <thread>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>
#include <csignal>

#include "TestSupport.h"

namespace idv::test {

namespace fs = std::filesystem;

namespace {
const char* kOrthanc = "/usr/sbin/Orthanc";
}

int freePort() {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof a;
  if (s < 0 || ::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      ::getsockname(s, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
    if (s >= 0) {
      ::close(s);
    }
    throw std::runtime_error("no free TCP port on 127.0.0.1");
  }
  const int port = ntohs(a.sin_port);
  ::close(s);
  return port;
}

bool OrthancServer::available() {
  return fs::exists(kOrthanc);
}

OrthancServer::OrthancServer(const Options& o) : aet_(o.aet) {
  std::random_device rd;
  dir_ = fs::temp_directory_path() /
         ("idv-orthanc-" + std::to_string(::getpid()) + "-" + std::to_string(rd() % 1000000));
  fs::create_directories(dir_ / "db");
  dicom_port_ = freePort();
  http_port_ = freePort();
  while (http_port_ == dicom_port_) {
    http_port_ = freePort();
  }
  nlohmann::json c = {
      {"Name", "idv-test"},
      {"StorageDirectory", (dir_ / "db").string()},
      {"IndexDirectory", (dir_ / "db").string()},
      {"HttpServerEnabled", true},
      {"HttpPort", http_port_},
      {"RemoteAccessAllowed", false},
      {"AuthenticationEnabled", false},
      {"DicomServerEnabled", true},
      {"DicomAet", o.aet},
      {"DicomPort", dicom_port_},
      {"DicomCheckCalledAet", true},
      {"DicomAlwaysAllowEcho", true},
      {"DicomAlwaysAllowStore", true},
      {"DicomAlwaysAllowFind", false},
      {"DicomAlwaysAllowGet", false},
      {"DicomAlwaysAllowMove", false},
      {"DicomCheckModalityHost", false},
      {"DicomScuTimeout", 5},
      {"Plugins", nlohmann::json::array()},
      {"LuaScripts", nlohmann::json::array()},
      {"SaveJobs", false},
      {"StableAge", 1},
      {"DicomModalities", nlohmann::json::object()},
  };
  if (!o.modality_aet.empty() && o.modality_port > 0) {
    c["DicomModalities"]["idv"] = {
        {"AET", o.modality_aet}, {"Host", "127.0.0.1"}, {"Port", o.modality_port}};
  }
  for (const auto& script : o.lua_scripts) {
    c["LuaScripts"].push_back(script.string());
  }
  if (!o.tls_certificate.empty()) {
    c["DicomTlsEnabled"] = true;
    c["DicomTlsCertificate"] = o.tls_certificate.string();
    c["DicomTlsPrivateKey"] = o.tls_private_key.string();
    c["DicomTlsTrustedCertificates"] = o.tls_trusted_client.string();
    c["DicomTlsRemoteCertificateRequired"] = true;
  }
  std::ofstream(dir_ / "orthanc.json") << c.dump(2);
  const std::string config = (dir_ / "orthanc.json").string();
  const std::string log = (dir_ / "orthanc.log").string();
  pid_ = ::fork();
  if (pid_ == 0) {
    std::freopen(log.c_str(), "w", stdout);
    std::freopen(log.c_str(), "a", stderr);
    ::execl(kOrthanc, kOrthanc, config.c_str(), static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (std::chrono::steady_clock::now() < until) {
    std::string out;
    if (run("curl -sf http://127.0.0.1:" + std::to_string(http_port_) + "/system", &out) == 0) {
      return;
    }
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      std::ifstream in(log);
      const std::string text((std::istreambuf_iterator<char>(in)), {});
      std::error_code ec;
      fs::remove_all(dir_, ec);
      throw std::runtime_error("Orthanc exited at start: " + text);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ::kill(pid_, SIGKILL);
  ::waitpid(pid_, nullptr, 0);
  std::error_code ec;
  fs::remove_all(dir_, ec);
  throw std::runtime_error("Orthanc did not answer on its REST port within 30 s");
}

OrthancServer::~OrthancServer() {
  if (pid_ > 0) {
    ::kill(pid_, SIGTERM);
    int status = 0;
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (::waitpid(pid_, &status, WNOHANG) == 0 && std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, &status, WNOHANG);
  }
  std::error_code ec;
  fs::remove_all(dir_, ec);
}

std::string OrthancServer::node() const {
  return aet_ + "@127.0.0.1:" + std::to_string(dicom_port_);
}

int OrthancServer::upload(const fs::path& folder) const {
  int n = 0;
  for (const auto& e : fs::recursive_directory_iterator(folder)) {
    if (!e.is_regular_file()) {
      continue;
    }
    std::string out;
    if (run("curl -sf -X POST --data-binary @\"" + e.path().string() +
                "\" http://127.0.0.1:" + std::to_string(http_port_) + "/instances",
            &out) == 0) {
      ++n;
    }
  }
  return n;
}

nlohmann::json OrthancServer::get(const std::string& path) const {
  std::string out;
  if (run("curl -sf http://127.0.0.1:" + std::to_string(http_port_) + path, &out) != 0) {
    throw std::runtime_error("Orthanc REST GET " + path + " failed: " + out);
  }
  return nlohmann::json::parse(out);
}

}  // namespace idv::test
