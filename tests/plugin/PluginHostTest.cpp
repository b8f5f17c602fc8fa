// The host's plugin discovery and job runner: the built plugins load from the plugin folder;
// a plugin for another interface, another API version, a missing capability, a world-writable
// file or folder, a non-plugin library or a duplicate is refused with the reason; jobs report
// progress, end on the UI thread, cancel, and fail with the exception's text.
#include <gtest/gtest.h>

#include <QDockWidget>
#include <QFile>
#include <QFileInfo>
#include <QPushButton>
#include <QTabWidget>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <thread>

#include "QtWait.h"
#include "TestSupport.h"
#include "idv/core/Errors.h"
#include "idv/plugin/DatasetSources.h"
#include "idv/plugin/HostWindow.h"
#include "idv/plugin/JobRunner.h"
#include "idv/plugin/PluginRegistry.h"

namespace {

using namespace idv;
using namespace idv::plugin;
using test::waitFor;
namespace fs = std::filesystem;

const PluginRecord* byFile(const std::vector<PluginRecord>& r, const std::string& name) {
  for (const PluginRecord& p : r) {
    if (QFileInfo(p.file).fileName().toStdString() == name) {
      return &p;
    }
  }
  return nullptr;
}

TEST(PluginRegistry, BuiltPluginsLoadFromThePluginFolder) {
  PluginRegistry registry;
  const std::vector<PluginRecord> r = registry.discover({IDV_PLUGIN_DIR});
  const PluginRecord* imp = byFile(r, "idv-importance.so");
  const PluginRecord* sl = byFile(r, "idv-slices.so");
  ASSERT_NE(imp, nullptr);
  ASSERT_NE(sl, nullptr);
  EXPECT_TRUE(imp->loaded) << imp->reason.toStdString();
  EXPECT_TRUE(sl->loaded) << sl->reason.toStdString();
  EXPECT_EQ(imp->name, "importance-driven");
  EXPECT_EQ(sl->name, "slices");
  EXPECT_NE(imp->plugin, nullptr);
  EXPECT_TRUE(imp->requirements.contains("jobs"));
}

TEST(PluginRegistry, LoadedPluginsAttachToTheHostAndShareTheCursor) {
  PluginRegistry registry;
  HostWindow w;
  for (const PluginRecord& r : registry.discover({IDV_PLUGIN_DIR})) {
    ASSERT_TRUE(r.loaded) << r.reason.toStdString();
    w.addPlugin(r.plugin);
  }
  w.resize(1100, 800);
  w.show();
  // Each plugin put up its view; the importance-driven one its docks and menu.
  QStringList tabs;
  for (int i = 0; i < w.viewTabs()->count(); ++i) {
    tabs << w.viewTabs()->tabText(i);
  }
  EXPECT_EQ(tabs, (QStringList{"Importance-driven", "Slices"}));
  EXPECT_NE(w.findChild<QDockWidget*>("findingsDock"), nullptr);
  EXPECT_NE(w.findChild<QDockWidget*>("dceDock"), nullptr);
  w.setDataset(breastDemo());
  // The importance plugin's DCE analysis (15 s) is not what this test is about: cancelled.
  auto* cancel = w.findChild<QPushButton*>("cancelJob");
  ASSERT_NE(cancel, nullptr);
  ASSERT_TRUE(waitFor([&] {
    if (w.busy()) {
      cancel->click();
    }
    return !w.busy();
  }));
  // The slices plugin shows the dataset and follows the cursor moved elsewhere.
  w.viewTabs()->setCurrentIndex(1);
  auto* viewer = w.findChild<QWidget*>("slicesViewer");
  ASSERT_NE(viewer, nullptr);
  const QImage before = viewer->grab().toImage();
  int lit = 0;
  for (int y = 0; y < before.height(); y += 4) {
    for (int x = 0; x < before.width(); x += 4) {
      lit += qGray(before.pixel(x, y)) > 30 ? 1 : 0;
    }
  }
  EXPECT_GT(lit, 200);
  w.cursor()->scroll(views::SliceOrientation::Axial, 10);
  w.cursorMoved(nullptr);
  EXPECT_NE(viewer->grab().toImage(), before);
}

TEST(PluginRegistry, DefaultFoldersAreTheInstallFolderAndTheEnvironmentOnly) {
  qputenv("IDV_PLUGIN_PATH", "/opt/a::/opt/b/");
  const QStringList f = PluginRegistry::defaultFolders("/usr/local/bin");
  qunsetenv("IDV_PLUGIN_PATH");
  ASSERT_EQ(f.size(), 3);
  EXPECT_EQ(f[0], "/usr/local/lib/idv/plugins");
  EXPECT_EQ(f[1], "/opt/a");
  EXPECT_EQ(f[2], "/opt/b");
}

TEST(PluginRegistry, WrongInterfaceVersionOrCapabilityIsRefusedWithTheReason) {
  PluginRegistry registry;
  const std::vector<PluginRecord> r = registry.discover({IDV_BAD_PLUGIN_DIR});
  const PluginRecord* iid = byFile(r, "idv-test-wrong-iid.so");
  const PluginRecord* ver = byFile(r, "idv-test-wrong-version.so");
  const PluginRecord* more = byFile(r, "idv-test-needs-more.so");
  ASSERT_NE(iid, nullptr);
  ASSERT_NE(ver, nullptr);
  ASSERT_NE(more, nullptr);
  EXPECT_FALSE(iid->loaded);
  EXPECT_EQ(iid->reason.toStdString(),
            "interface org.example.OtherHost/1, this host loads org.idv.WorkstationPlugin/1");
  EXPECT_FALSE(ver->loaded);
  EXPECT_EQ(ver->reason.toStdString(), "plugin API version 99, this host has version 1");
  EXPECT_FALSE(more->loaded);
  EXPECT_EQ(more->reason.toStdString(), "requires \"network\", which this host does not provide");
  for (const PluginRecord* p : {iid, ver, more}) {
    EXPECT_EQ(p->plugin, nullptr);
  }
}

TEST(PluginRegistry, WorldWritableFileOrFolderAndDuplicatesAreRefused) {
  test::TempDir dir("plugins");
  fs::permissions(dir.path(), fs::perms::others_write, fs::perm_options::remove);
  const fs::path good = fs::path(IDV_PLUGIN_DIR) / "idv-slices.so";
  fs::copy_file(good, dir / "idv-slices-copy.so");
  fs::permissions(dir / "idv-slices-copy.so", fs::perms::others_write, fs::perm_options::add);
  {
    PluginRegistry registry;
    const auto r = registry.discover({QString::fromStdString(dir.path().string())});
    ASSERT_EQ(r.size(), 1u);
    EXPECT_FALSE(r[0].loaded);
    EXPECT_EQ(r[0].reason.toStdString(), "the file is writable by others");
  }
  fs::permissions(dir / "idv-slices-copy.so", fs::perms::others_write, fs::perm_options::remove);
  fs::create_directory(dir / "open");
  fs::copy_file(good, dir / "open" / "idv-slices-open.so");
  fs::permissions(dir / "open", fs::perms::others_all, fs::perm_options::add);
  {
    PluginRegistry registry;
    const auto r = registry.discover({QString::fromStdString((dir / "open").string())});
    ASSERT_EQ(r.size(), 1u);
    EXPECT_FALSE(r[0].loaded);
    EXPECT_NE(r[0].reason.toStdString().find("is writable by others"), std::string::npos);
  }
  fs::permissions(dir / "open", fs::perms::others_all, fs::perm_options::remove);
  {
    // The copy is the same plugin as the built one: the second of the same name is refused.
    PluginRegistry registry;
    const auto r = registry.discover({IDV_PLUGIN_DIR, QString::fromStdString(dir.path().string())});
    const PluginRecord* copy = byFile(r, "idv-slices-copy.so");
    ASSERT_NE(copy, nullptr);
    EXPECT_FALSE(copy->loaded);
    EXPECT_EQ(copy->reason.toStdString(), "a plugin named slices is already loaded");
  }
}

TEST(PluginRegistry, NonPluginLibraryAndTextFilesAreHandled) {
  test::TempDir dir("plugins-other");
  fs::permissions(dir.path(), fs::perms::others_write, fs::perm_options::remove);
  {
    QFile f(QString::fromStdString((dir / "fake.so").string()));
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    f.write("not an ELF file");
  }
  {
    QFile f(QString::fromStdString((dir / "README.txt").string()));
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    f.write("text");
  }
  PluginRegistry registry;
  const auto r = registry.discover({QString::fromStdString(dir.path().string())});
  ASSERT_EQ(r.size(), 1u);  // the text file is not a library and not listed
  EXPECT_FALSE(r[0].loaded);
  EXPECT_EQ(r[0].reason.toStdString(), "not a Qt plugin (no plugin metadata)");
}

TEST(JobRunner, ProgressThenDoneOnTheUiThreadInOrder) {
  JobRunner runner;
  std::vector<double> fractions;
  std::vector<std::string> events;
  QObject::connect(&runner, &JobRunner::progress,
                   [&](const QString&, double f) { fractions.push_back(f); });
  QObject::connect(&runner, &JobRunner::finished,
                   [&](const QString& title, bool ok, const QString&) {
                     events.push_back(title.toStdString() + (ok ? " ok" : " failed"));
                   });
  const auto ui = std::this_thread::get_id();
  std::thread::id workThread;
  bool doneOnUi = false;
  runner.run(Job{"first",
                 [&](ProgressDelegate& p) {
                   workThread = std::this_thread::get_id();
                   ProgressScope scope(&p, "counting");
                   for (int i = 0; i <= 1000; ++i) {
                     scope.update(i / 1000.0);
                   }
                 },
                 [&] {
                   doneOnUi = std::this_thread::get_id() == ui;
                   events.push_back("first done");
                 },
                 {}});
  runner.run(Job{"second", [](ProgressDelegate&) { throw InputError("bad.dcm: truncated"); },
                 [&] { events.push_back("second done"); },
                 [&](const std::string& why) { events.push_back("second: " + why); }});
  ASSERT_TRUE(waitFor([&] { return events.size() == 4; }));
  EXPECT_NE(workThread, ui);
  EXPECT_TRUE(doneOnUi);
  EXPECT_EQ(events, (std::vector<std::string>{"first done", "first ok",
                                              "second: bad.dcm: truncated", "second failed"}));
  // At most one report per percent (plus start and end), ending at 1.
  EXPECT_LE(fractions.size(), 104u);
  EXPECT_DOUBLE_EQ(fractions.back(), 1.0);
  EXPECT_FALSE(runner.busy());
}

// A job whose work has ended is still busy until its done has run on the UI thread: whoever
// polls busy() (a waiting test, the close guard) never reads a result done has not applied yet.
TEST(JobRunner, AJobIsBusyUntilItsDoneHasRunOnTheUiThread) {
  JobRunner runner;
  std::atomic<bool> worked{false};
  bool doneRan = false;
  runner.run(Job{"short", [&](ProgressDelegate&) { worked = true; }, [&] { doneRan = true; }, {}});
  // The UI thread does not process events here, so done cannot run yet.
  while (!worked.load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the worker is idle again
  EXPECT_TRUE(runner.busy());
  EXPECT_FALSE(doneRan);
  ASSERT_TRUE(waitFor([&] { return doneRan; }));
  EXPECT_FALSE(runner.busy());
}

TEST(JobRunner, CancelStopsTheRunningJobAndDestructionJoins) {
  std::atomic<bool> running{false};
  std::string why;
  {
    JobRunner runner;
    runner.run(Job{"endless",
                   [&](ProgressDelegate& p) {
                     ProgressScope scope(&p, "waiting");
                     running = true;
                     while (true) {
                       scope.update(0.5);
                       std::this_thread::sleep_for(std::chrono::milliseconds(1));
                     }
                   },
                   {},
                   [&](const std::string& w) { why = w; }});
    ASSERT_TRUE(waitFor([&] { return running.load(); }));
    runner.cancel();
    ASSERT_TRUE(waitFor([&] { return !why.empty(); }));
    EXPECT_EQ(why, "cancelled");
    // A second endless job still running when the runner is destroyed: cancelled and joined.
    running = false;
    runner.run(Job{"endless again",
                   [&](ProgressDelegate& p) {
                     ProgressScope scope(&p, "waiting");
                     running = true;
                     while (true) {
                       scope.update(0.5);
                     }
                   },
                   {},
                   {}});
    ASSERT_TRUE(waitFor([&] { return running.load(); }));
  }
  SUCCEED();
}

}  // namespace
