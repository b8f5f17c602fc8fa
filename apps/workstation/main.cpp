// idv-workstation: the Qt6 workstation on a DICOM folder or, by default, the demo thorax
// phantom (nodules as focus). --screenshot FILE writes the four views once the 3D view shows
// its full-quality frame; --quit-after-render then exits (for tests and CI).
#include <QApplication>
#include <QCommandLineParser>
#include <QTimer>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "WorkstationWindow.h"
#include "idv/core/Errors.h"
#include "idv/dicom/SeriesLoader.h"
#include "idv/importance/SceneJson.h"
#include "idv/phantoms/ThoraxPhantom.h"

namespace {

using namespace idv;

std::filesystem::path resources() {
  if (const char* env = std::getenv("IDV_RESOURCES")) {
    return env;
  }
  return IDV_RESOURCES_DIR;
}

}  // namespace

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  QApplication::setApplicationName("idv-workstation");
  QCommandLineParser cli;
  cli.setApplicationDescription(
      "idv workstation: importance-driven 3D view linked to slice viewers");
  cli.addHelpOption();
  const QCommandLineOption open({"o", "open"}, "DICOM folder or DICOMDIR to open", "path");
  const QCommandLineOption shot("screenshot", "write the four views to this PNG once rendered",
                                "file");
  const QCommandLineOption quit("quit-after-render", "exit after the screenshot");
  const QCommandLineOption size("size", "window size WxH (default 1024x1024)", "WxH", "1024x1024");
  cli.addOptions({open, shot, quit, size});
  cli.process(app);
  try {
    std::shared_ptr<const CtVolume> ct;
    std::shared_ptr<const LabelVolume> focus;
    if (cli.isSet(open)) {
      dicom::LoadedSeries s = dicom::loadPath(cli.value(open).toStdString());
      if (s.isFloat() || s.modality != "CT") {
        throw InputError(cli.value(open).toStdString() +
                         ": the workstation opens CT series (HU) for now");
      }
      ct = std::make_shared<const CtVolume>(std::move(s.int16_phases.front()));
    } else {
      phantoms::ThoraxSpec spec;
      spec.size = {256, 256, 80};
      spec.spacing_mm = {1.4, 1.4, 4.0};
      spec.effects = phantoms::EffectSpec::parse("noise,pve");
      phantoms::ThoraxPhantom p = phantoms::makeThorax(spec);
      ct = std::make_shared<const CtVolume>(std::move(p.hu));
      focus = std::make_shared<const LabelVolume>(std::move(p.nodules));
    }
    importance::Scene scene;
    scene.volumes.emplace_back(ct);
    const auto preset = [](const char* name) {
      return importance::transferFunctionFromJson(nlohmann::json{{"preset", name}}, resources(),
                                                  "workstation");
    };
    importance::SceneObject chest;
    chest.name = "chest";
    chest.importance = 0.1;
    chest.tf = preset("ct-lung");
    chest.shaded = true;
    scene.objects = {chest};
    if (focus) {
      scene.labels = focus;
      importance::SceneObject nodules;
      nodules.name = "nodules";
      nodules.source.kind = importance::ObjectSource::Kind::Label;
      nodules.importance = 1.0;
      nodules.tf = preset("nodule-red");
      nodules.shaded = true;
      scene.objects.push_back(nodules);
      scene.compositing = importance::Compositing::MImPConical;
      scene.effects.halo = true;
    }
    scene.sample_distance_mm = 1.0;
    scene.camera = importance::cameraFromJson(
        nlohmann::json{{"from", "anterior"}, {"elevation", 10}}, scene.geometry(), 512, 512);
    const QStringList wh = cli.value(size).split('x');
    workstation::WorkstationWindow window(ct, focus, std::move(scene));
    window.resize(wh.size() == 2 ? wh[0].toInt() : 1024, wh.size() == 2 ? wh[1].toInt() : 1024);
    window.show();
    if (cli.isSet(shot)) {
      const QString file = cli.value(shot);
      const bool exitAfter = cli.isSet(quit);
      // Poll until the 3D view shows the full-quality frame of its current camera.
      auto* poll = new QTimer(&window);
      QObject::connect(poll, &QTimer::timeout, &window, [&window, poll, file, exitAfter] {
        views::View3D& v = window.view3d();
        if (v.busy() || v.imageDownsample() != 1 || v.imageCameraSerial() != v.cameraSerial()) {
          return;
        }
        poll->stop();
        if (!window.grab().save(file, "PNG")) {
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
  } catch (const std::exception& e) {
    std::fprintf(stderr, "idv-workstation: error: %s\n", e.what());
    return 1;
  }
}
