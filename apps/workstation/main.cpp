// idv-workstation: the Qt6 workstation host. Loads its plugins (the install's plugin folder and
// IDV_PLUGIN_PATH only), then opens a DICOM folder or DICOMDIR (--open), a demo phantom
// (--demo thorax|breast; the default), and shows them. --screenshot FILE writes the window once
// every job has ended and every view shows its final picture; --quit-after-render then exits
// (for tests and CI).
#include <QApplication>
#include <QCommandLineParser>
#include <QTimer>
#include <cstdio>

#include "idv/core/MemoryPolicy.h"
#include "idv/plugin/DatasetSources.h"
#include "idv/plugin/HostWindow.h"
#include "idv/plugin/PluginRegistry.h"

int main(int argc, char** argv) {
  idv::keepFreedMemoryForReuse();  // stages reuse freed volumes (core/MemoryPolicy.h)
  QApplication app(argc, argv);
  QApplication::setApplicationName("idv-workstation");
  QCommandLineParser cli;
  cli.setApplicationDescription(
      "idv workstation: importance-driven 3D view linked to slice viewers");
  cli.addHelpOption();
  const QCommandLineOption open({"o", "open"}, "DICOM folder or DICOMDIR to open", "path");
  const QCommandLineOption demo("demo", "demo phantom to open: thorax (default) or breast", "name",
                                "thorax");
  const QCommandLineOption shot("screenshot", "write the window to this PNG once rendered", "file");
  const QCommandLineOption quit("quit-after-render", "exit after the screenshot");
  const QCommandLineOption size("size", "window size WxH (default 1400x1000)", "WxH", "1400x1000");
  const QCommandLineOption plugins("list-plugins", "print the plugins found and exit");
  cli.addOptions({open, demo, shot, quit, size, plugins});
  cli.process(app);

  idv::plugin::HostWindow window;
  idv::plugin::PluginRegistry registry;
  std::vector<idv::plugin::PluginRecord> records = registry.discover(
      idv::plugin::PluginRegistry::defaultFolders(QCoreApplication::applicationDirPath()));
  for (const idv::plugin::PluginRecord& r : records) {
    if (r.loaded) {
      window.addPlugin(r.plugin);
    }
  }
  window.setPluginRecords(records);
  if (cli.isSet(plugins)) {
    std::printf("%s", window.pluginReport().toLocal8Bit().constData());
    return 0;
  }
  const QStringList wh = cli.value(size).split('x');
  window.resize(wh.size() == 2 ? wh[0].toInt() : 1400, wh.size() == 2 ? wh[1].toInt() : 1000);
  window.show();
  bool failed = false;
  QObject::connect(&window, &idv::plugin::HostWindow::jobFinished, &window,
                   [&failed](const QString& title, bool ok, const QString&) {
                     failed = failed || (!ok && title.startsWith("Scanning")) ||
                              (!ok && title.startsWith("Loading"));
                   });
  try {
    if (cli.isSet(open)) {
      window.openPath(cli.value(open));
    } else if (cli.value(demo) == "breast") {
      window.setDataset(idv::plugin::breastDemo());
    } else if (cli.value(demo) == "thorax") {
      window.setDataset(idv::plugin::thoraxDemo());
    } else {
      std::fprintf(stderr, "idv-workstation: --demo %s: unknown (thorax or breast)\n",
                   cli.value(demo).toLocal8Bit().constData());
      return 2;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "idv-workstation: error: %s\n", e.what());
    return 1;
  }
  if (cli.isSet(shot)) {
    const QString file = cli.value(shot);
    const bool exitAfter = cli.isSet(quit);
    // Poll until a dataset is open, no job runs and every view shows its final picture, twice
    // in a row (a finished job may start a render).
    auto* poll = new QTimer(&window);
    auto quiet = std::make_shared<int>(0);
    QObject::connect(poll, &QTimer::timeout, &window,
                     [&window, &failed, poll, file, exitAfter, quiet] {
                       if (failed) {
                         poll->stop();
                         QApplication::exit(1);
                         return;
                       }
                       if (!window.dataset() || window.busy()) {
                         *quiet = 0;
                         return;
                       }
                       if (++*quiet < 3) {
                         return;
                       }
                       poll->stop();
                       if (!window.saveScreenshot(file, true)) {
                         std::fprintf(stderr, "idv-workstation: %s: cannot write the screenshot\n",
                                      file.toLocal8Bit().constData());
                         QApplication::exit(1);
                         return;
                       }
                       std::printf("wrote %s\n", file.toLocal8Bit().constData());
                       std::fflush(stdout);
                       if (exitAfter) {
                         QTimer::singleShot(0, [] { QApplication::quit(); });
                       }
                     });
    poll->start(100);
  }
  return QApplication::exec();
}
