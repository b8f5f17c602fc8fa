// Security: network code lives in dicom/net only. No plugin can reach the network (none links a
// networking library or calls the socket API); the programs link DCMTK's dcmnet (through
// dicom/net) and nothing else that talks on a network; no other library of ours refers to the
// socket API or to dcmnet; and a program opens no internet socket unless a PACS command is
// given a node -- checked by tracing the programs' system calls. The plugin folder the build
// installs into is not writable by others.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "TestSupport.h"

namespace {

namespace fs = std::filesystem;

std::vector<std::string> plugins() {
  std::vector<std::string> p;
  for (const auto& e : fs::directory_iterator(IDV_PLUGIN_DIR)) {
    if (e.path().extension() == ".so") {
      p.push_back(e.path().string());
    }
  }
  return p;
}

const std::vector<const char*> kSocketCalls = {"socket",        "connect", "getaddrinfo",
                                               "gethostbyname", "bind",    "listen",
                                               "accept",        "sendto",  "recvfrom"};

/// The socket-API functions among the undefined symbols `nm` lists for a binary or archive.
std::vector<std::string> socketCalls(const std::string& nmCommand) {
  std::string out;
  EXPECT_EQ(idv::test::run(nmCommand + " 2>/dev/null", &out), 0) << nmCommand;
  std::istringstream lines(out);
  std::string line;
  std::vector<std::string> found;
  while (std::getline(lines, line)) {
    const std::string sym = line.substr(line.find_last_of(' ') + 1);
    const std::string name = sym.substr(0, sym.find('@'));
    for (const char* f : kSocketCalls) {
      if (name == f) {
        found.push_back(name);
      }
    }
  }
  return found;
}

TEST(NoNetwork, NoPluginLinksANetworkLibraryOrCallsTheSocketApi) {
  const auto p = plugins();
  ASSERT_GE(p.size(), 2u);  // the importance and the slices plugins
  for (const std::string& b : p) {
    std::string out;
    ASSERT_EQ(idv::test::run("ldd " + b, &out), 0) << out;
    for (const char* lib :
         {"libQt6Network", "libdcmnet", "libdcmtls", "libcurl", "libssl", "libgnutls"}) {
      EXPECT_EQ(out.find(lib), std::string::npos) << b << " links " << lib;
    }
    EXPECT_TRUE(socketCalls("nm -D --undefined-only " + b).empty()) << b;
  }
}

TEST(NoNetwork, ProgramsLinkNoNetworkLibraryButDcmtksThroughDicomNet) {
  for (const std::string b : {IDV_CLI, IDV_WORKSTATION}) {
    std::string out;
    ASSERT_EQ(idv::test::run("ldd " + b, &out), 0) << out;
    for (const char* lib : {"libQt6Network", "libcurl", "libgnutls"}) {
      EXPECT_EQ(out.find(lib), std::string::npos) << b << " links " << lib;
    }
  }
  std::string out;
  ASSERT_EQ(idv::test::run(std::string("ldd ") + IDV_CLI, &out), 0);
  EXPECT_NE(out.find("libdcmnet"), std::string::npos) << "idv pacs links dcmnet";
}

// Every archive of ours but dicom/net's: no reference to the socket API or to dcmnet's
// association, DIMSE or SCU/SCP code. dicom/net's own archive does refer to them (the check
// sees what it looks for).
TEST(NoNetwork, OnlyDicomNetRefersToTheSocketApiOrToDcmnet) {
  int archives = 0;
  bool netSeen = false;
  for (const auto& e : fs::recursive_directory_iterator(IDV_BUILD_DIR)) {
    const std::string name = e.path().filename().string();
    // The suites' own helpers (libidv_test_*: the test Orthanc talks DICOM over a socket) are no
    // part of the product.
    if (e.path().extension() != ".a" || name.rfind("libidv_", 0) != 0 ||
        name.rfind("libidv_test_", 0) == 0) {
      continue;
    }
    std::string out;
    ASSERT_EQ(idv::test::run("nm -C --undefined-only " + e.path().string() + " 2>/dev/null", &out),
              0);
    const bool dcmnet =
        out.find("DcmSCU") != std::string::npos || out.find("DcmSCP") != std::string::npos ||
        out.find("ASC_") != std::string::npos || out.find("DIMSE_") != std::string::npos;
    if (name == "libidv_dicom_net.a") {
      netSeen = true;
      EXPECT_TRUE(dcmnet) << name;
      continue;
    }
    ++archives;
    EXPECT_FALSE(dcmnet) << name << " refers to dcmnet";
    EXPECT_TRUE(socketCalls("nm --undefined-only " + e.path().string()).empty()) << name;
  }
  EXPECT_TRUE(netSeen);
  EXPECT_GE(archives, 10);
}

/// The internet sockets (AF_INET, AF_INET6) a command opens, from strace's record.
std::vector<std::string> internetSockets(const std::string& command, int* status) {
  idv::test::TempDir dir("strace");
  const fs::path log = dir / "trace.txt";
  std::string out;
  *status = idv::test::run(
      "strace -f -qq -e trace=socket -o " + log.string() + " " + command + " > /dev/null 2>&1",
      &out);
  std::ifstream in(log);
  std::vector<std::string> found;
  std::string line;
  while (std::getline(in, line)) {
    if (line.find("AF_INET") != std::string::npos) {
      found.push_back(line);
    }
  }
  return found;
}

TEST(NoNetwork, NoInternetSocketUnlessAPacsCommandIsGivenANode) {
  if (!idv::test::haveProgram("strace")) {
    GTEST_SKIP() << "strace is not installed (Debian package strace): not traced";
  }
  idv::test::TempDir dir("no-socket");
  int status = 0;
  const std::string cli = IDV_CLI;
  const std::string ct = (dir / "ct").string();
  EXPECT_TRUE(
      internetSockets(cli + " phantom thorax --size 48x48x12 --spacing 6,6,20 --out " + ct, &status)
          .empty());
  EXPECT_EQ(status, 0);
  EXPECT_TRUE(internetSockets(cli + " info " + ct, &status).empty());
  EXPECT_EQ(status, 0);
  EXPECT_TRUE(internetSockets("env QT_QPA_PLATFORM=offscreen " + std::string(IDV_WORKSTATION) +
                                  " --list-plugins",
                              &status)
                  .empty());
  EXPECT_EQ(status, 0);
  // A PACS command without a node: refused before any socket (no pacs.json here).
  const std::string noConfig = "env IDV_PACS_CONFIG=" + (dir / "none.json").string() + " ";
  EXPECT_TRUE(internetSockets(noConfig + cli + " pacs echo", &status).empty());
  EXPECT_NE(status, 0);
  // The check sees a socket when there is one: echo to a port nobody listens on.
  EXPECT_FALSE(internetSockets(cli + " pacs echo --pacs NOBODY@127.0.0.1:9", &status).empty());
  EXPECT_NE(status, 0);
}

TEST(PluginFolder, IsNotWritableByOthers) {
  const auto perms = fs::status(IDV_PLUGIN_DIR).permissions();
  EXPECT_EQ(perms & fs::perms::others_write, fs::perms::none);
}

}  // namespace
