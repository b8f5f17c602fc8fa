// Security: no idv program or plugin can reach the network -- none links a networking library
// (Qt Network, DCMTK's dcmnet, curl, TLS) or calls the socket API -- and the plugin folder the
// build installs into is not writable by others.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "TestSupport.h"

namespace {

std::vector<std::string> programs() {
  std::vector<std::string> p = {IDV_CLI, IDV_WORKSTATION};
  for (const auto& e : std::filesystem::directory_iterator(IDV_PLUGIN_DIR)) {
    if (e.path().extension() == ".so") {
      p.push_back(e.path().string());
    }
  }
  return p;
}

TEST(NoNetwork, NoProgramOrPluginLinksANetworkLibrary) {
  const auto p = programs();
  ASSERT_GE(p.size(), 4u);  // idv, idv-workstation and the two plugins
  for (const std::string& b : p) {
    std::string out;
    ASSERT_EQ(idv::test::run("ldd " + b, &out), 0) << out;
    for (const char* lib : {"libQt6Network", "libdcmnet", "libcurl", "libssl", "libgnutls"}) {
      EXPECT_EQ(out.find(lib), std::string::npos) << b << " links " << lib;
    }
  }
}

TEST(NoNetwork, NoProgramOrPluginCallsTheSocketApi) {
  for (const std::string& b : programs()) {
    std::string out;
    ASSERT_EQ(idv::test::run("nm -D --undefined-only " + b, &out), 0) << out;
    std::istringstream lines(out);
    std::string line;
    while (std::getline(lines, line)) {
      const std::string sym = line.substr(line.find_last_of(' ') + 1);
      const std::string name = sym.substr(0, sym.find('@'));
      for (const char* f : {"socket", "connect", "getaddrinfo", "gethostbyname", "bind", "listen",
                            "accept", "sendto", "recvfrom"}) {
        EXPECT_NE(name, f) << b << " calls " << f;
      }
    }
  }
}

TEST(PluginFolder, IsNotWritableByOthers) {
  const auto perms = std::filesystem::status(IDV_PLUGIN_DIR).permissions();
  EXPECT_EQ(perms & std::filesystem::perms::others_write, std::filesystem::perms::none);
}

}  // namespace
