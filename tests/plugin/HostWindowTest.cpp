// The host window without plugins: File > Open scans in the background, asks which series when
// the folder holds several (descriptions without patient data), loads the chosen one; a load
// cancelled from the status bar leaves the open dataset as it was; a folder without images is
// an error naming it; screenshots are written whole or not at all; Help > Plugins reports.
#include <gtest/gtest.h>

#include <QPushButton>

#include "QtWait.h"
#include "TestSupport.h"
#include "idv/plugin/DatasetSources.h"
#include "idv/plugin/HostWindow.h"

namespace {

using namespace idv;
using namespace idv::plugin;

using test::waitFor;

class HostWindowTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<test::TempDir>("host");
    std::string out;
    ASSERT_EQ(test::run(std::string(IDV_CLI) + " phantom thorax --out " +
                            (*dir_ / "two/ct").string() + " --size 128x128x40 --spacing 2.8,2.8,8",
                        &out),
              0)
        << out;
    ASSERT_EQ(test::run(std::string(IDV_CLI) + " phantom breast-dce --out " +
                            (*dir_ / "two/mr").string() + " --size 64x64x16 --phases 3",
                        &out),
              0)
        << out;
    ASSERT_EQ(
        test::run(std::string(IDV_CLI) + " phantom thorax --out " + (*dir_ / "big").string(), &out),
        0)
        << out;
  }
  static void TearDownTestSuite() { dir_.reset(); }
  static std::unique_ptr<test::TempDir> dir_;
};
std::unique_ptr<test::TempDir> HostWindowTest::dir_;

TEST_F(HostWindowTest, SeveralSeriesAskWhichAndTheChosenOneLoads) {
  for (const char* want : {"CT", "DCE"}) {
    HostWindow w;
    QStringList offered;
    w.setSeriesChooser([&](const QStringList& items) {
      offered = items;
      for (int i = 0; i < items.size(); ++i) {
        if (items[i].startsWith(want)) {
          return i;
        }
      }
      return -1;
    });
    w.openPath(QString::fromStdString((*dir_ / "two").string()));
    ASSERT_TRUE(waitFor([&] { return w.dataset() != nullptr; })) << w.statusText().toStdString();
    EXPECT_GE(offered.size(), 5) << offered.join("\n").toStdString();  // DCE, CT, 3 phases
    EXPECT_TRUE(offered.front().startsWith("DCE: 3 phases")) << offered.front().toStdString();
    for (const QString& item : offered) {
      EXPECT_EQ(item.indexOf("PHANTOM"), -1) << "patient data in " << item.toStdString();
    }
    EXPECT_EQ(w.dataset()->modality, std::string(want) == "CT" ? "CT" : "MR");
    if (std::string(want) == "DCE") {
      EXPECT_EQ(w.dataset()->phases.size(), 3u);
      EXPECT_EQ(w.dataset()->phase_times_s.size(), 3u);
      // The phantom's tumour SEG references the first phase: it becomes the mask.
      ASSERT_NE(w.dataset()->mask, nullptr);
      EXPECT_EQ(w.dataset()->mask_name, "SEG");
      EXPECT_GT(w.dataset()->mask->countVoxels(1), 0);
    } else {
      EXPECT_EQ(w.dataset()->geometry().size().z, 40);
    }
    EXPECT_EQ(w.windowTitle().indexOf("PHANTOM"), -1);
  }
}

TEST_F(HostWindowTest, ChooserCancelledOrNoImagesLeaveTheDatasetAsItWas) {
  HostWindow w;
  w.setDataset(thoraxDemo());
  const auto before = w.dataset();
  w.setSeriesChooser([](const QStringList&) { return -1; });
  bool finished = false;
  QObject::connect(&w, &HostWindow::jobFinished, [&](const QString& t, bool, const QString&) {
    finished = finished || t.startsWith("Scanning");
  });
  w.openPath(QString::fromStdString((*dir_ / "two").string()));
  ASSERT_TRUE(waitFor([&] { return finished && !w.busy(); }));
  EXPECT_EQ(w.dataset(), before);
  EXPECT_EQ(w.statusText().toStdString(), "Open cancelled");

  test::TempDir empty("host-empty");
  finished = false;
  QString message;
  QObject::connect(&w, &HostWindow::jobFinished,
                   [&](const QString&, bool ok, const QString& m) { message = ok ? "" : m; });
  w.openPath(QString::fromStdString(empty.path().string()));
  ASSERT_TRUE(waitFor([&] { return finished && !w.busy(); }));
  EXPECT_EQ(w.dataset(), before);
  EXPECT_NE(message.indexOf(QString::fromStdString(empty.path().string())), -1)
      << message.toStdString();
  EXPECT_NE(message.indexOf("no CT or MR image series"), -1) << message.toStdString();
}

TEST_F(HostWindowTest, CancellingTheLoadKeepsTheOpenDataset) {
  HostWindow w;
  w.setDataset(thoraxDemo());
  const auto before = w.dataset();
  QString failed;
  QObject::connect(&w.jobs(), &JobRunner::started, [&](const QString& title) {
    if (title.startsWith("Loading")) {
      w.findChild<QPushButton*>("cancelJob")->click();  // the status bar's Cancel
    }
  });
  QObject::connect(&w, &HostWindow::jobFinished, [&](const QString& t, bool ok, const QString& m) {
    if (t.startsWith("Loading") && !ok) {
      failed = m;
    }
  });
  w.openPath(QString::fromStdString((*dir_ / "big" / "CT").string()));
  ASSERT_TRUE(waitFor([&] { return !failed.isEmpty() || w.dataset() != before; }));
  EXPECT_EQ(failed.toStdString(), "cancelled");
  EXPECT_EQ(w.dataset(), before);
}

TEST_F(HostWindowTest, ScreenshotsAreWholeOrAbsentAndThePluginReportSaysWhy) {
  HostWindow w;
  w.resize(400, 300);
  w.show();
  test::TempDir out("host-shot");
  EXPECT_TRUE(w.saveScreenshot(QString::fromStdString((out / "w.png").string()), true));
  EXPECT_TRUE(std::filesystem::exists(out / "w.png"));
  int files = 0;  // the screenshot and no temporary beside it
  for (const auto& e : std::filesystem::directory_iterator(out.path())) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1);
  const auto bad = out / "missing" / "w.png";
  EXPECT_FALSE(w.saveScreenshot(QString::fromStdString(bad.string()), true));
  EXPECT_FALSE(std::filesystem::exists(bad));
  PluginRecord refused;
  refused.file = "/opt/x/libbad.so";
  refused.reason = "the file is writable by others";
  w.setPluginRecords({refused});
  EXPECT_NE(w.pluginReport().indexOf("Refused: /opt/x/libbad.so"), -1);
  EXPECT_NE(w.pluginReport().indexOf("writable by others"), -1);
  EXPECT_NE(w.statusText().indexOf("1 plugin(s) refused"), -1);
}

}  // namespace
