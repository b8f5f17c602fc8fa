// The PACS node as the command line and pacs.json give it, and what a retrieval does before it
// touches the network: every malformed input refused with the text and the reason.
#include <gtest/gtest.h>

#include <fstream>

#include "DicomFixtures.h"
#include "TestSupport.h"
#include "idv/core/Errors.h"
#include "idv/dicom/Scanner.h"
#include "idv/dicom/net/PacsNode.h"
#include "idv/dicom/net/PacsRetrieve.h"

namespace idv {
namespace {

using dicom::net::PacsConfig;
using dicom::net::PacsNode;

using test::errorOf;

TEST(PacsNode, ParsesAetAtHostPort) {
  const PacsNode n = PacsNode::parse("ORTHANC@pacs.example.org:4242", "READER1");
  EXPECT_EQ(n.called_aet, "ORTHANC");
  EXPECT_EQ(n.host, "pacs.example.org");
  EXPECT_EQ(n.port, 4242);
  EXPECT_EQ(n.calling_aet, "READER1");
  EXPECT_EQ(n.label(), "ORTHANC@pacs.example.org:4242");
  EXPECT_FALSE(n.tls.has_value());
}

TEST(PacsNode, RefusesWhatIsNotANode) {
  EXPECT_EQ(errorOf([] { PacsNode::parse("ORTHANC:4242", "IDV"); }),
            "PACS node 'ORTHANC:4242': expected AET@HOST:PORT");
  EXPECT_EQ(errorOf([] { PacsNode::parse("A@h:0", "IDV"); }),
            "PACS node 'A@h:0': port '0' is not 1-65535");
  EXPECT_EQ(errorOf([] { PacsNode::parse("A@h:4242x", "IDV"); }),
            "PACS node 'A@h:4242x': port '4242x' is not 1-65535");
  EXPECT_NE(errorOf([] {
              PacsNode::parse("AN_AE_TITLE_TOO_LONG@h:1", "IDV");
            }).find("is not an AE title"),
            std::string::npos);
  EXPECT_NE(errorOf([] { PacsNode::parse("A@h:1", "BAD\\AET"); }).find("our AE title"),
            std::string::npos);
}

TEST(PacsConfig, ReadsNamedNodesWithTlsRelativeToTheFile) {
  test::TempDir dir("pacs-config");
  std::ofstream(dir / "pacs.json") << R"({"aet": "READER1", "storage_port": 11112,
    "nodes": {"main": {"aet": "PACS1", "host": "10.0.0.5", "port": 104, "timeout_s": 3},
              "secure": {"aet": "PACS2", "host": "pacs2", "port": 2762,
                         "tls": {"ca": "ca.pem", "certificate": "/etc/me.pem", "key": "me.key"}}}})";
  const PacsConfig c = PacsConfig::readFile(dir / "pacs.json");
  EXPECT_EQ(c.calling_aet, "READER1");
  EXPECT_EQ(c.storage_port, 11112);
  ASSERT_EQ(c.nodes.size(), 2U);
  const PacsNode& main = c.node("main");
  EXPECT_EQ(main.label(), "PACS1@10.0.0.5:104");
  EXPECT_EQ(main.calling_aet, "READER1");
  EXPECT_EQ(main.timeout_s, 3);
  const PacsNode& secure = c.node("secure");
  ASSERT_TRUE(secure.tls.has_value());
  EXPECT_EQ(secure.tls->trusted_ca, dir / "ca.pem");
  EXPECT_EQ(secure.tls->certificate, "/etc/me.pem");
  EXPECT_EQ(secure.tls->private_key, dir / "me.key");
  EXPECT_EQ(errorOf([&] { (void)c.node("other"); }),
            "no PACS node \"other\" in the configuration (nodes: main, secure)");
}

TEST(PacsConfig, MalformedFilesNameTheFileAndTheKey) {
  test::TempDir dir("pacs-config-bad");
  const auto errorFor = [&](const std::string& text) {
    std::ofstream(dir / "p.json") << text;
    return errorOf([&] { (void)PacsConfig::readFile(dir / "p.json"); });
  };
  const std::string f = (dir / "p.json").string() + ": ";
  EXPECT_EQ(errorFor("{\"nodes\": {\"a\": {\"aet\": \"X\", \"host\": \"h\"}}}"),
            f + "node \"a\" needs \"aet\", \"host\" and \"port\"");
  EXPECT_EQ(errorFor("{\"nodes\": {\"a\": {\"aet\": \"X\", \"host\": \"h\", \"port\": 70000}}}"),
            f + "node \"a\" \"port\" is not a port (1-65535)");
  EXPECT_EQ(errorFor("{\"storage_port\": \"x\", \"nodes\": {}}"),
            f + "\"storage_port\" is not a port (1-65535)");
  EXPECT_EQ(errorFor("{\"aet\": \"IDV\"}"), f + "\"nodes\" (an object of named nodes) is missing");
  EXPECT_EQ(
      errorFor("{\"nodes\": {\"a\": {\"aet\": \"X\", \"host\": \"h\", \"port\": 1, \"tls\": {}}}}"),
      f + "node \"a\" \"tls\" needs \"ca\" (the PEM file of the CA to trust)");
  EXPECT_NE(errorFor("{not json").find(f + "not JSON"), std::string::npos);
  EXPECT_EQ(errorOf([&] { (void)PacsConfig::readFile(dir / "missing.json"); }),
            (dir / "missing.json").string() + ": cannot read the PACS configuration");
}

// A retrieval checks its request before any network or folder: nothing is created.
TEST(PacsRetrieve, BadRequestsAreRefusedBeforeAnythingIsWritten) {
  test::TempDir dir("pacs-bad-request");
  const PacsNode n = PacsNode::parse("NOBODY@127.0.0.1:9", "IDV");
  EXPECT_EQ(errorOf([&] { dicom::net::retrieve(n, {}, dir / "out"); }),
            "retrieve: give a study UID or a series UID");
  EXPECT_EQ(errorOf([&] {
              dicom::net::retrieve(n, {"1.2.3", "../../etc"}, dir / "out");
            }),
            "retrieve: '../../etc' is not a UID");
  dicom::net::RetrieveOptions move;
  move.method = dicom::net::RetrieveMethod::Move;
  EXPECT_NE(errorOf([&] {
              dicom::net::retrieve(n, {"1.2.3", ""}, dir / "out", move);
            }).find("storage port is not configured"),
            std::string::npos);
  PacsNode secure = n;
  secure.tls = dicom::net::TlsFiles{"ca.pem", {}, {}};
  move.storage_port = 11112;
  EXPECT_NE(errorOf([&] {
              dicom::net::retrieve(secure, {"1.2.3", ""}, dir / "out", move);
            }).find("the node asks for TLS and idv's storage SCP listens without it"),
            std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

// A retrieval in progress lives in a hidden folder of the dataset folder: scanning the dataset
// folder meanwhile sees only the complete series.
TEST(PacsRetrieve, TheScannerSkipsHiddenFoldersSuchAsARetrievalInProgress) {
  test::TempDir dir("pacs-hidden");
  test::writeRampSeries(dir / "1.2.3");
  test::writeRampSeries(dir / ".idv-retrieving-1-0");
  const dicom::ScanResult scan = dicom::scan(dir.path());
  EXPECT_EQ(scan.allSeries().size(), 1U);
  EXPECT_EQ(scan.dicom_files, 8U);  // the 8 slices of the complete one
}

}  // namespace
}  // namespace idv
