// File > Open from PACS against a real PACS (Orthanc on 127.0.0.1, started by the test): the
// dialog searches by patient ID, lists the series, retrieves the chosen one into the local
// cache and the host opens it; a node that is not there is said in the dialog; File > Send
// folder to PACS stores a report's SEG back (its HTML skipped) and Orthanc then holds it.
#include <gtest/gtest.h>

#include <QLabel>
#include <fstream>

#include "DicomFixtures.h"
#include "OrthancServer.h"
#include "QtWait.h"
#include "TestSupport.h"
#include "idv/dicom/SegWriter.h"
#include "idv/plugin/HostWindow.h"
#include "idv/plugin/PacsDialog.h"

namespace {

using namespace idv;
using namespace idv::plugin;
using test::waitFor;
namespace fs = std::filesystem;

TEST(PacsDialog, SearchRetrieveOpenAndSendAReportBack) {
  if (!test::OrthancServer::available()) {
    GTEST_SKIP() << "Orthanc is not installed (Debian package orthanc): PACS dialog not tested";
  }
  test::OrthancServer orthanc(test::freePort());
  test::TempDir dir("pacs-dialog");
  dicom::SeriesMetadata meta;
  meta.patient_id = "WS-001";
  meta.patient_name = "DOE^JANE";
  const test::SyntheticSeries ct =
      test::writeRampSeries(dir / "seed", {32, 32, 16}, {0.8, 0.8, 2.5}, identity3(), meta);
  ASSERT_EQ(orthanc.upload(dir / "seed"), 16);
  qputenv("IDV_PACS_CACHE", QByteArray::fromStdString((dir / "cache").string()));
  qputenv("IDV_PACS_CONFIG", QByteArray::fromStdString((dir / "no-pacs.json").string()));

  HostWindow w;
  {  // A pacs.json that cannot be read: the dialog opens and says why.
    std::ofstream(dir / "bad-pacs.json") << "{not json";
    qputenv("IDV_PACS_CONFIG", QByteArray::fromStdString((dir / "bad-pacs.json").string()));
    const PacsDialog bad(w);
    EXPECT_NE(bad.status().indexOf("bad-pacs.json: not JSON"), -1) << bad.status().toStdString();
    qputenv("IDV_PACS_CONFIG", QByteArray::fromStdString((dir / "no-pacs.json").string()));
  }
  PacsDialog* d = w.pacsDialog();
  int found = -2;
  QObject::connect(d, &PacsDialog::searched, [&](int n) { found = n; });
  d->setNode(QString::fromStdString(orthanc.node()), "IDV");
  d->setPatientId("WS-001");
  d->search();
  ASSERT_TRUE(waitFor([&] { return found != -2 && !w.busy(); })) << d->status().toStdString();
  EXPECT_EQ(found, 1);
  EXPECT_EQ(d->seriesCount(), 1);
  EXPECT_NE(d->status().indexOf("1 patient(s), 1 series"), -1) << d->status().toStdString();

  d->retrieveSelected();  // nothing selected yet
  EXPECT_EQ(d->status().toStdString(), "Select a study or a series to retrieve");
  ASSERT_TRUE(d->select(QString::fromStdString(ct.written.series_uid)));
  bool opened = false;
  QObject::connect(&w, &HostWindow::datasetOpened, [&] { opened = true; });
  d->retrieveSelected();
  ASSERT_TRUE(waitFor([&] { return opened && !w.busy(); })) << w.statusText().toStdString();
  ASSERT_NE(w.dataset(), nullptr);
  EXPECT_EQ(w.dataset()->series_uid, ct.written.series_uid);
  const CtVolume& shown = *w.dataset()->phases.front();
  ASSERT_EQ(shown.voxelCount(), ct.volume.voxelCount());
  EXPECT_EQ(shown.at(5, 7, 9), ct.volume.at(5, 7, 9));
  const fs::path cached = dir / "cache" / ct.written.study_uid / ct.written.series_uid;
  EXPECT_EQ(std::distance(fs::directory_iterator(cached), fs::directory_iterator()), 16);

  // A node nobody answers at: the dialog says so, the list stays.
  const int closed = test::freePort();
  d->setNode(QString("NOBODY@127.0.0.1:%1").arg(closed), "IDV");
  found = -2;
  d->search();
  ASSERT_TRUE(waitFor([&] { return found != -2 && !w.busy(); }));
  EXPECT_EQ(found, -1);
  EXPECT_NE(d->status().indexOf("nothing listens at 127.0.0.1"), -1) << d->status().toStdString();
  EXPECT_EQ(d->seriesCount(), 1);

  // A report folder back to the PACS: its SEG sent, its HTML skipped.
  LabelVolume labels(ct.volume.geometry());
  labels.voxels().at(16, 16, 8) = 1;
  labels.setLabel({1, "nodule", {255, 0, 0}});
  fs::create_directories(dir / "report");
  const auto seg =
      dicom::writeSegmentation(labels, ct.written, meta, dir / "report" / "nodules-seg.dcm");
  std::ofstream(dir / "report" / "report.html") << "<html></html>";
  d->setNode(QString::fromStdString(orthanc.node()), "IDV");
  int sent = -1;
  QObject::connect(&w, &HostWindow::sentToPacs, [&](int n) { sent = n; });
  w.sendToPacs(QString::fromStdString((dir / "report").string()));
  ASSERT_TRUE(waitFor([&] { return sent >= 0 && !w.busy(); })) << w.statusText().toStdString();
  EXPECT_EQ(sent, 1);
  bool held = false;
  for (const auto& s : orthanc.get("/series?expand")) {
    held = held || (s["MainDicomTags"].value("SeriesInstanceUID", "") == seg.series_uid &&
                    s["MainDicomTags"].value("Modality", "") == "SEG");
  }
  EXPECT_TRUE(held);
  qunsetenv("IDV_PACS_CACHE");
  qunsetenv("IDV_PACS_CONFIG");
}

}  // namespace
