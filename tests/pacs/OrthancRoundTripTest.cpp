// idv against a real PACS: Orthanc on 127.0.0.1, started per test with its own configuration and
// storage, seeded through its REST API. Query, retrieval by C-GET and by C-MOVE, sending a SEG
// back; a refused association, a node that does not answer, nothing listening, an unknown move
// destination and a retrieval cancelled halfway -- each with the error a reader would see, and
// none leaving a half series in the dataset folder.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include "DicomFixtures.h"
#include "OrthancServer.h"
#include "TestSupport.h"
#include "idv/core/Errors.h"
#include "idv/dicom/SegWriter.h"
#include "idv/dicom/SeriesLoader.h"
#include "idv/dicom/net/PacsQuery.h"
#include "idv/dicom/net/PacsRetrieve.h"
#include "idv/dicom/net/PacsStore.h"

namespace idv {
namespace {

namespace fs = std::filesystem;
namespace net = dicom::net;
using test::OrthancServer;

using test::errorOf;

/// No series folder and no retrieval folder left in `dir` (it may not exist at all).
bool emptyOrMissing(const fs::path& dir) {
  return !fs::exists(dir) || fs::is_empty(dir);
}

/// Orthanc with two CT series of two patients (8 and 12 slices); idv is the modality "IDV".
struct Pacs {
  int move_port = test::freePort();
  OrthancServer orthanc{move_port};
  test::TempDir seed{"pacs-seed"};
  test::SyntheticSeries ct;
  test::SyntheticSeries other;

  Pacs() {
    dicom::SeriesMetadata a;
    a.patient_id = "LUNG-001";
    a.patient_name = "DOE^JANE";
    a.study_date = "20261201";
    a.series_description = "chest 1 mm";
    ct = test::writeRampSeries(seed / "a", {16, 12, 8}, {0.8, 0.7, 2.5}, identity3(), a);
    dicom::SeriesMetadata b;
    b.patient_id = "LUNG-002";
    b.patient_name = "ROE^RICHARD";
    b.study_date = "20250301";
    other = test::writeRampSeries(seed / "b", {16, 12, 12}, {0.8, 0.7, 2.5}, identity3(), b);
    EXPECT_EQ(orthanc.upload(seed.path()), 20);
  }
  [[nodiscard]] net::PacsNode node(const std::string& ours = "IDV") const {
    net::PacsNode n = net::PacsNode::parse(orthanc.node(), ours);
    n.timeout_s = 5;
    return n;
  }
};

void expectSameVoxels(const fs::path& folder, const CtVolume& expected) {
  const dicom::LoadedSeries got = dicom::loadPath(folder);
  ASSERT_EQ(got.int16_phases.size(), 1U);
  const auto& v = got.int16_phases.front();
  ASSERT_EQ(v.voxelCount(), expected.voxelCount());
  for (std::size_t n = 0; n < v.voxelCount(); ++n) {
    ASSERT_EQ(v.data()[n], expected.data()[n]) << "voxel " << n;
  }
}

TEST(Orthanc, EchoFindGetMoveAndSendASegBack) {
  if (!OrthancServer::available()) {
    GTEST_SKIP() << "Orthanc is not installed (Debian package orthanc): PACS tests skipped";
  }
  Pacs pacs;
  const net::PacsNode node = pacs.node();
  net::echo(node);

  // Find: all, then by patient, by name wildcard, by date range and by modality.
  const auto all = net::find(node, {});
  ASSERT_EQ(all.size(), 2U);
  net::QueryKeys byId;
  byId.patient_id = "LUNG-001";
  const auto one = net::find(node, byId);
  ASSERT_EQ(one.size(), 1U);
  EXPECT_EQ(one[0].name, "DOE^JANE");
  ASSERT_EQ(one[0].studies.size(), 1U);
  EXPECT_EQ(one[0].studies[0].uid, pacs.ct.written.study_uid);
  EXPECT_EQ(one[0].studies[0].date, "20261201");
  ASSERT_EQ(one[0].studies[0].series.size(), 1U);
  const net::SeriesMatch& s = one[0].studies[0].series[0];
  EXPECT_EQ(s.uid, pacs.ct.written.series_uid);
  EXPECT_EQ(s.modality, "CT");
  EXPECT_EQ(s.instances, 8);
  EXPECT_EQ(s.description, "chest 1 mm");
  net::QueryKeys byName;
  byName.patient_name = "ROE*";
  EXPECT_EQ(net::find(node, byName).at(0).id, "LUNG-002");
  net::QueryKeys byDate;
  byDate.date_from = "20260101";
  EXPECT_EQ(net::find(node, byDate).size(), 1U);
  net::QueryKeys mr;
  mr.modality = "MR";
  EXPECT_TRUE(net::find(node, mr).empty());
  const nlohmann::json j = net::toJson(one);
  EXPECT_EQ(j["patients"][0]["studies"][0]["series"][0]["uid"], pacs.ct.written.series_uid);

  // C-GET of the series (its study found by a query), then C-MOVE of the other patient's study.
  test::TempDir out("pacs-get");
  const net::RetrieveResult got = net::retrieve(node, {"", pacs.ct.written.series_uid}, out / "d");
  ASSERT_EQ(got.series.size(), 1U);
  EXPECT_EQ(got.instances, 8);
  EXPECT_EQ(got.series[0].folder, out / "d" / pacs.ct.written.series_uid);
  expectSameVoxels(got.series[0].folder, pacs.ct.volume);
  net::RetrieveOptions move;
  move.method = net::RetrieveMethod::Move;
  move.storage_port = pacs.move_port;
  const net::RetrieveResult moved =
      net::retrieve(node, {pacs.other.written.study_uid, ""}, out / "d", move);
  ASSERT_EQ(moved.series.size(), 1U);
  EXPECT_EQ(moved.instances, 12);
  expectSameVoxels(moved.series[0].folder, pacs.other.volume);
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(out / "d")) {
    ++entries;
  }
  EXPECT_EQ(entries, 2U);  // the two series folders, no retrieval folder left
  // Retrieved again: the folder replaced by a complete copy, not doubled.
  EXPECT_EQ(net::retrieve(node, {"", pacs.ct.written.series_uid}, out / "d").instances, 8);
  EXPECT_EQ(std::distance(fs::directory_iterator(got.series[0].folder), fs::directory_iterator()),
            8);

  // A SEG of the retrieved series, sent back: Orthanc then holds it in the same study.
  LabelVolume labels(pacs.ct.volume.geometry());
  labels.voxels().at(8, 6, 4) = 1;
  labels.setLabel({1, "nodule", {255, 0, 0}});
  dicom::SeriesMetadata meta;
  meta.patient_id = "LUNG-001";
  meta.patient_name = "DOE^JANE";
  const auto seg = dicom::writeSegmentation(labels, pacs.ct.written, meta, out / "seg.dcm");
  EXPECT_EQ(net::store(node, {out / "seg.dcm"}).sent, 1);
  bool found = false;
  for (const auto& series : pacs.orthanc.get("/series?expand")) {
    if (series["MainDicomTags"].value("SeriesInstanceUID", "") == seg.series_uid) {
      found = series["MainDicomTags"].value("Modality", "") == "SEG";
    }
  }
  EXPECT_TRUE(found) << "Orthanc does not hold the SEG series " << seg.series_uid;
  const auto afterSend = net::find(node, byId);
  EXPECT_EQ(afterSend.at(0).studies.at(0).series.size(), 2U);  // the CT and its SEG
}

TEST(Orthanc, AWrongCalledAeTitleIsRefusedWithTheNodeNamed) {
  if (!OrthancServer::available()) {
    GTEST_SKIP() << "Orthanc is not installed: PACS tests skipped";
  }
  Pacs pacs;
  net::PacsNode wrong = pacs.node();
  wrong.called_aet = "NOTORTHANC";
  const std::string e = errorOf([&] { net::echo(wrong); });
  EXPECT_EQ(e.rfind(wrong.label() + ": association: association rejected", 0), 0U) << e;
  // A calling AE title Orthanc does not know: the association stands (echo is open to all),
  // the query is refused.
  const net::PacsNode stranger = pacs.node("STRANGER");
  net::echo(stranger);
  const std::string f = errorOf([&] { (void)net::find(stranger, {}); });
  EXPECT_EQ(f.rfind(stranger.label() + ": C-FIND", 0), 0U) << f;
}

TEST(Orthanc, AMoveNobodyReceivesOrToAStrangerFailsAndLeavesNothing) {
  if (!OrthancServer::available()) {
    GTEST_SKIP() << "Orthanc is not installed: PACS tests skipped";
  }
  Pacs pacs;
  test::TempDir out("pacs-move-fails");
  // Orthanc sends IDV's instances to move_port; idv listens on another port: every
  // sub-operation fails, and the error says where to look.
  net::RetrieveOptions move;
  move.method = net::RetrieveMethod::Move;
  move.storage_port = test::freePort();
  const std::string e = errorOf([&] {
    net::retrieve(pacs.node(), {pacs.ct.written.study_uid, ""}, out / "d", move);
  });
  EXPECT_EQ(e.rfind(pacs.node().label() + ": C-MOVE: ", 0), 0U) << e;
  EXPECT_TRUE(emptyOrMissing(out / "d")) << e;
  // A calling AE title Orthanc has no modality for: the move is refused.
  move.storage_port = pacs.move_port;
  const std::string f = errorOf([&] {
    net::retrieve(pacs.node("STRANGER"), {pacs.ct.written.study_uid, ""}, out / "d", move);
  });
  EXPECT_EQ(f.rfind(pacs.node("STRANGER").label() + ": C-", 0), 0U) << f;  // FIND or MOVE
  EXPECT_TRUE(emptyOrMissing(out / "d")) << f;
}

TEST(Orthanc, ARetrievalCancelledHalfwayLeavesNoHalfSeries) {
  if (!OrthancServer::available()) {
    GTEST_SKIP() << "Orthanc is not installed: PACS tests skipped";
  }
  Pacs pacs;
  test::TempDir out("pacs-cancel");
  // A series retrieved before stays as it was.
  ASSERT_EQ(net::retrieve(pacs.node(), {"", pacs.ct.written.series_uid}, out / "d").instances, 8);
  /// Asks to stop at the 4th of 12 instances.
  class StopAtFourth final : public ProgressDelegate {
   public:
    int updates = 0;
    void start(std::string_view) override {}
    bool update(double f) override { return f <= 0.0 || ++updates < 4; }
    void complete() override {}
  } stop;
  EXPECT_THROW(
      net::retrieve(pacs.node(), {"", pacs.other.written.series_uid}, out / "d", {}, &stop),
      Cancelled);
  EXPECT_EQ(stop.updates, 4);
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(out / "d")) {
    left.push_back(e.path().filename().string());
  }
  EXPECT_EQ(left, std::vector<std::string>{pacs.ct.written.series_uid});
  expectSameVoxels(out / "d" / pacs.ct.written.series_uid, pacs.ct.volume);
}

/// A TCP port that accepts connections and never says a word.
class SilentPeer {
 public:
  SilentPeer() : port_(test::freePort()) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = htons(static_cast<std::uint16_t>(port_));
    const int one = 1;
    ::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(fd_, 4) != 0) {
      throw std::runtime_error("cannot listen on 127.0.0.1");
    }
  }
  SilentPeer(const SilentPeer&) = delete;
  SilentPeer& operator=(const SilentPeer&) = delete;
  ~SilentPeer() { ::close(fd_); }
  [[nodiscard]] int port() const { return port_; }

 private:
  int port_;
  int fd_ = -1;
};

TEST(PacsFailures, ANodeThatDoesNotAnswerTimesOutAndNothingListeningIsSaid) {
  SilentPeer silent;  // the kernel completes the TCP handshake; no DICOM answer ever comes
  net::PacsNode n =
      net::PacsNode::parse("SILENT@127.0.0.1:" + std::to_string(silent.port()), "IDV");
  n.timeout_s = 1;
  const auto t0 = std::chrono::steady_clock::now();
  const std::string e = errorOf([&] { net::echo(n); });
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(e, n.label() + ": association: no answer within 1 s");
  EXPECT_LT(s, 5.0);
  EXPECT_GE(s, 0.9);

  const int closed = test::freePort();  // nobody listens there
  const net::PacsNode none =
      net::PacsNode::parse("NONE@127.0.0.1:" + std::to_string(closed), "IDV");
  EXPECT_EQ(errorOf([&] { net::echo(none); }),
            none.label() + ": association: nothing listens at 127.0.0.1:" + std::to_string(closed) +
                " (connection refused)");
  // Retrieval from such a node: the error, and no folder content.
  test::TempDir out("pacs-none");
  EXPECT_NE(errorOf([&] {
              net::retrieve(none, {"1.2.3", ""}, out / "d");
            }).find("nothing listens"),
            std::string::npos);
  EXPECT_TRUE(emptyOrMissing(out / "d"));
}

/// A self-signed certificate and its key for CN=127.0.0.1 (openssl), PEM.
void makeCertificate(const fs::path& cert, const fs::path& key) {
  std::string out;
  ASSERT_EQ(test::run("openssl req -x509 -newkey rsa:2048 -nodes -days 2 -subj /CN=127.0.0.1 "
                      "-keyout " +
                          key.string() + " -out " + cert.string() + " 2>&1",
                      &out),
            0)
      << out;
}

TEST(Orthanc, ANodeThatAsksForTlsIsReachedThroughDcmtlsAndRefusesPlainDicom) {
  if (!OrthancServer::available() || !test::haveProgram("openssl")) {
    GTEST_SKIP() << "Orthanc or openssl is not installed: DICOM TLS not tested";
  }
  test::TempDir certs("pacs-tls");
  makeCertificate(certs / "orthanc.pem", certs / "orthanc.key");
  makeCertificate(certs / "idv.pem", certs / "idv.key");
  OrthancServer::Options o;
  o.tls_certificate = certs / "orthanc.pem";
  o.tls_private_key = certs / "orthanc.key";
  o.tls_trusted_client = certs / "idv.pem";
  OrthancServer orthanc(o);
  net::PacsNode node = net::PacsNode::parse(orthanc.node(), "IDV");
  node.timeout_s = 5;
  const std::string plain = errorOf([&] { net::echo(node); });
  EXPECT_EQ(plain.rfind(node.label() + ": association: ", 0), 0U) << plain;
  node.tls = net::TlsFiles{certs / "orthanc.pem", certs / "idv.pem", certs / "idv.key"};
  net::echo(node);
  // Our certificate is what Orthanc trusts: another one is refused.
  makeCertificate(certs / "other.pem", certs / "other.key");
  node.tls = net::TlsFiles{certs / "orthanc.pem", certs / "other.pem", certs / "other.key"};
  const std::string stranger = errorOf([&] { net::echo(node); });
  EXPECT_EQ(stranger.rfind(node.label() + ": association: ", 0), 0U) << stranger;
  // A peer whose certificate we do not trust: refused on our side.
  node.tls = net::TlsFiles{certs / "other.pem", certs / "idv.pem", certs / "idv.key"};
  EXPECT_EQ(errorOf([&] { net::echo(node); }).rfind(node.label() + ": association: ", 0), 0U);
  // Files that are not there are named before any connection.
  node.tls = net::TlsFiles{certs / "missing.pem", {}, {}};
  EXPECT_EQ(errorOf([&] { net::echo(node); }),
            node.label() + ": TLS: cannot read " + (certs / "missing.pem").string());
}

}  // namespace
}  // namespace idv
