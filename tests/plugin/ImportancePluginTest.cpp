// The importance-driven plugin in the real host window (offscreen): detection on the demo CT
// fills the findings table and focuses the first finding (cursor on it, 3D view turned
// to its best view); selecting findings changes the focus; "next finding" walks the table; a
// mode change in the rendering panel reaches the renderer; a click in the 3D view on a finding
// moves the cursor onto it; a double-click maximises a view. Breast DCE demo: the phase slider
// switches the phase, curves have their kinetic type, measurements and the STL export work; the
// 3D context (subtraction, kinetic colours), the nipple mark, Cancel during the analysis.
// The reader: decisions, a nodule added by Shift+click, axes redrawn by dragging in the axial
// view, all restored on reopening; File > Export report on a DICOM series.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QSlider>
#include <QTableView>
#include <QTableWidget>
#include <QTest>
#include <QToolButton>

#include "QtWait.h"
#include "TestSupport.h"
#include "idv/dicom/MeasurementReport.h"
#include "idv/importance/FindingImportance.h"
#include "idv/phantoms/PhantomWriter.h"
#include "idv/phantoms/ThoraxPhantom.h"
#include "idv/plugin/DatasetSources.h"
#include "idv/plugin/HostWindow.h"
#include "idv/plugin/ImportancePlugin.h"
#include "idv/plugin/LesionsPanel.h"
#include "idv/reading/ReadingJson.h"

namespace {

using namespace idv;
using namespace idv::plugin;

std::filesystem::path resources() {
  return std::filesystem::path(IDV_SOURCE_DIR) / "resources";
}

using test::waitFor;

struct Workstation {
  HostWindow window;
  ImportancePlugin* plugin = new ImportancePlugin(resources(), &window);
  Workstation() {
    window.addPlugin(plugin);
    window.resize(1200, 900);
    window.show();
  }
  /// Opens the demo CT and waits for detection and the first finding's best view; returns the
  /// number of findings.
  int openThoraxAndWait(std::shared_ptr<Dataset> dataset = thoraxDemo()) {
    int detected = -1;
    int bestView = -1;
    // Connected for this wait only: the lambdas write to this frame's locals, and a later
    // "go to finding" emits bestViewApplied again (it once wrote into a dead stack frame).
    const QMetaObject::Connection c1 = QObject::connect(
        plugin, &ImportancePlugin::detectionFinished, [&](int n) { detected = n; });
    const QMetaObject::Connection c2 =
        QObject::connect(plugin, &ImportancePlugin::bestViewApplied, [&](int f) { bestView = f; });
    window.setDataset(std::move(dataset));
    EXPECT_TRUE(waitFor([&] { return detected >= 0 && bestView >= 0 && !window.busy(); }));
    QObject::disconnect(c1);
    QObject::disconnect(c2);
    EXPECT_EQ(bestView, 0);
    return detected;
  }
  /// The demo CT as a series with this UID (its reading file is kept under it).
  int openThoraxAsSeries(const std::string& series_uid) {
    auto d = thoraxDemo();
    d->series_uid = series_uid;
    return openThoraxAndWait(d);
  }
};

TEST(ImportancePlugin, DetectionFocusesTheFirstFindingAndSelectionChangesTheFocus) {
  Workstation ws;
  const int detected = ws.openThoraxAndWait();
  ASSERT_GE(detected, 3);
  ImportanceWorkspace* w = ws.plugin->workspace();
  const std::vector<Finding>& f = w->findings();
  // The first finding is the focus, the cursor sits on its centre, on the axial slice of its
  // long axis (where the axes are drawn).
  EXPECT_EQ(w->focusFindings(), std::vector<int>{0});
  const Vec3 at = ws.window.cursor()->position();
  EXPECT_LT(std::hypot(at[0] - f[0].center_lps[0], at[1] - f[0].center_lps[1]), 1e-6);
  EXPECT_LT(norm(at - findingViewPoint(f[0])), 1e-6);
  EXPECT_DOUBLE_EQ(at[2], f[0].long_axis.from_lps[2]);
  ASSERT_TRUE(w->scene().has_value());
  int focus = 0;
  for (const auto& o : w->scene()->objects) {
    focus += o.focus ? 1 : 0;
  }
  EXPECT_EQ(focus, 1);
  EXPECT_EQ(w->scene()->compositing, importance::Compositing::MImPConical);
  // The 3D view was turned away from the starting camera.
  const importance::Camera start = defaultCamera(*ws.window.dataset(), 64, 64);
  EXPECT_GT(norm(normalized(w->view3d().camera().position - w->view3d().camera().focal_point) -
                 normalized(start.position - start.focal_point)),
            1e-3);

  // Select two findings in the table: both are the focus.
  QTableView* table = ws.plugin->findingsPanel()->table();
  ASSERT_EQ(table->model()->rowCount(), detected);
  ws.plugin->findingsPanel()->select({0, 2});
  EXPECT_EQ(w->focusFindings(), (std::vector<int>{0, 2}));
  focus = 0;
  for (const auto& o : w->scene()->objects) {
    focus += o.focus ? 1 : 0;
  }
  EXPECT_EQ(focus, 2);

  // "Next finding" (key N) moves to the next row in the table's order.
  ws.plugin->findingsPanel()->select({0});
  QTest::keyClick(&ws.window, Qt::Key_N);
  const std::vector<int> sel = ws.plugin->findingsPanel()->selected();
  ASSERT_EQ(sel.size(), 1u);
  EXPECT_NE(sel[0], 0);
  EXPECT_LT(
      norm(ws.window.cursor()->position() - findingViewPoint(f[static_cast<std::size_t>(sel[0])])),
      1e-6);

  // Sorting by diameter sorts numerically.
  table->sortByColumn(FindingsModel::Diameter, Qt::AscendingOrder);
  double prev = -1.0;
  for (int r = 0; r < table->model()->rowCount(); ++r) {
    const double d =
        table->model()->index(r, FindingsModel::Diameter).data(Qt::UserRole).toDouble();
    EXPECT_GE(d, prev);
    prev = d;
  }
}

/// A user data folder of the test's own (XDG_DATA_HOME, where reading files go), unset again
/// when the test ends, also when an assertion ends it early.
class DataHome {
 public:
  explicit DataHome(const std::string& tag) : dir_(tag) {
    EXPECT_EQ(::setenv("XDG_DATA_HOME", dir_.path().c_str(), 1), 0);
  }
  DataHome(const DataHome&) = delete;
  DataHome& operator=(const DataHome&) = delete;
  ~DataHome() { ::unsetenv("XDG_DATA_HOME"); }
  [[nodiscard]] const std::filesystem::path& path() const { return dir_.path(); }

 private:
  test::TempDir dir_;
};

// The reader's decisions: A and the Reject button decide, the note is kept, a rejected finding
// is never the focus even when selected; the reading file lands in the user's data folder (not
// beside the data) and reopening the series restores every decision.
TEST(ImportancePlugin, DecisionsAreSavedPerSeriesAndRestoredOnReopen) {
  const DataHome data("reading-data");
  const std::string uid = "1.2.826.0.1.3680043.8.498.20261217";
  const auto open = [&](Workstation& ws) { return ws.openThoraxAsSeries(uid); };
  std::vector<std::string> ids;
  {
    Workstation ws;
    ASSERT_GE(open(ws), 2);
    FindingsPanel* panel = ws.plugin->findingsPanel();
    const auto& f = ws.plugin->workspace()->findings();
    ids = {f[0].id, f[1].id};
    panel->select({0});
    QTest::keyClick(&ws.window, Qt::Key_A);
    EXPECT_EQ(panel->model().reading().decisionOf(ids[0]).decision, reading::Decision::Accepted);
    panel->select({1});
    QTest::mouseClick(panel->findChild<QPushButton*>("rejectFinding"), Qt::LeftButton);
    auto* note = panel->findChild<QLineEdit*>("findingNote");
    ASSERT_NE(note, nullptr);
    note->setFocus();
    QTest::keyClicks(note, "vessel branch");
    QTest::keyClick(note, Qt::Key_Return);
    EXPECT_EQ(panel->model().reading().decisionOf(ids[1]).decision, reading::Decision::Rejected)
        << "typing R in the note must not reject";
    EXPECT_EQ(panel->model().reading().decisionOf(ids[1]).note, "vessel branch");
    // Selected together, only the accepted one is the focus; accepted again, it returns.
    panel->select({0, 1});
    EXPECT_EQ(ws.plugin->workspace()->focusFindings(), std::vector<int>{0});
    panel->decideSelected(reading::Decision::Uncertain);
    EXPECT_EQ(ws.plugin->workspace()->focusFindings(), (std::vector<int>{0, 1}));
    panel->select({1});
    QTest::keyClick(&ws.window, Qt::Key_R);
    EXPECT_TRUE(ws.plugin->workspace()->focusFindings().empty());
    panel->select({0});
    QTest::keyClick(&ws.window, Qt::Key_A);
    const auto table = panel->table()->model();
    EXPECT_EQ(table->index(0, FindingsModel::Decision).data().toString().toStdString(), "accepted");
  }
  const std::filesystem::path file = data.path() / "idv" / "readings" / uid / "decisions.json";
  ASSERT_TRUE(std::filesystem::exists(file)) << file;
  {
    Workstation ws;
    ASSERT_GE(open(ws), 2);
    FindingsPanel* panel = ws.plugin->findingsPanel();
    EXPECT_EQ(panel->model().reading().decisionOf(ids[0]).decision, reading::Decision::Accepted);
    EXPECT_EQ(panel->model().reading().decisionOf(ids[1]).decision, reading::Decision::Rejected);
    EXPECT_EQ(panel->model().reading().decisionOf(ids[1]).note, "vessel branch");
    panel->select({1});
    EXPECT_TRUE(ws.plugin->workspace()->focusFindings().empty()) << "a rejected finding is focus";
  }
}

/// The demo CT's phantom again, for its truth (thoraxDemo() makes the same voxels).
phantoms::ThoraxPhantom demoPhantom() {
  return phantoms::makeThorax(thoraxDemoSpec());
}

/// Widget position of an LPS point in a slice viewer (the point on its plane).
QPoint widgetPoint(const views::SliceViewer& v, const Vec3& lps) {
  const auto uv = views::SliceCursor::lpsToPixel(v.frame(), lps);
  const QPointF w = v.sliceToWidget({uv[0], uv[1]});
  return {static_cast<int>(std::lround(w.x())), static_cast<int>(std::lround(w.y()))};
}

// A nodule the reader adds by Shift+click in the axial view is segmented from the click and
// measured, becomes a row ("added") and the focus; a Shift+click off the lungs adds nothing and
// says why. A finding's long axis dragged by its endpoint in the axial view is the reader's
// axis. Reopened, the added nodule and the redrawn axis are back, the added one focusable.
TEST(ImportancePlugin, AddedNodulesAndRedrawnAxesAreMeasuredSavedAndRestored) {
  const DataHome data("reading-add");
  const std::string uid = "1.2.826.0.1.3680043.8.498.20261217.2";
  const auto open = [&](Workstation& ws) { return ws.openThoraxAsSeries(uid); };
  const phantoms::ThoraxPhantom truth = demoPhantom();
  int detected = 0;
  Diameter redrawn;
  std::string findingId;
  {
    Workstation ws;
    detected = open(ws);
    ASSERT_GE(detected, 2);
    ImportanceWorkspace* w = ws.plugin->workspace();
    FindingsPanel* panel = ws.plugin->findingsPanel();
    // The largest isolated solid nodule no finding lies on (else the largest isolated one: a
    // reader may mark what the detector found too).
    const phantoms::LesionTruth* target = nullptr;
    for (const auto& t : truth.truth.lesions) {
      if (t.context != "isolated" || t.type != FindingType::Solid || t.diameter_mm < 8.0) {
        continue;
      }
      bool found = false;
      for (const Finding& f : w->findings()) {
        found = found || norm(f.center_lps - t.center_lps) < 0.5 * t.diameter_mm;
      }
      const bool better = target == nullptr || (!found && t.diameter_mm > target->diameter_mm);
      if (better) {
        target = &t;
      }
    }
    ASSERT_NE(target, nullptr);
    w->moveCursorTo(target->center_lps);
    views::SliceViewer& axial = w->slice(views::SliceOrientation::Axial);
    QString added;
    QString refused;
    QObject::connect(ws.plugin, &ImportancePlugin::noduleAdded,
                     [&](const QString& id) { added = id; });
    QObject::connect(ws.plugin, &ImportancePlugin::noduleNotAdded,
                     [&](const QString& why) { refused = why; });
    QTest::mouseClick(&axial, Qt::LeftButton, Qt::ShiftModifier,
                      widgetPoint(axial, target->center_lps));
    ASSERT_TRUE(waitFor([&] { return !added.isEmpty() && !ws.window.busy(); }));
    EXPECT_EQ(added, "A01");
    const auto* table = panel->table()->model();
    ASSERT_EQ(panel->model().rowCount(), detected + 1);
    const int row = detected;  // added nodules follow the detected ones
    EXPECT_TRUE(panel->model().isAdded(row));
    EXPECT_EQ(panel->model().index(row, FindingsModel::Decision).data().toString(), "added");
    EXPECT_EQ(table->rowCount(), detected + 1);
    const Finding a = panel->model().reportedAt(row);
    EXPECT_EQ(a.id, "A01");
    std::printf("added %s: truth %.1f mm, long %.1f short %.1f mm, %.0f mm3 (truth %.0f)\n",
                target->name.c_str(), target->diameter_mm, a.long_axis.length_mm,
                a.short_axis.length_mm, a.volume_mm3, target->volume_mm3);
    EXPECT_NEAR(a.long_axis.length_mm, target->diameter_mm, 0.25 * target->diameter_mm);
    EXPECT_NEAR(a.volume_mm3, target->volume_mm3, 0.35 * target->volume_mm3);
    EXPECT_LT(norm(a.center_lps - target->center_lps), 2.0);  // the click, to the pixel
    // On the workspace too, selected, and the 3D view's focus.
    ASSERT_EQ(w->findings().size(), static_cast<std::size_t>(detected + 1));
    EXPECT_EQ(panel->selected(), std::vector<int>{row});
    EXPECT_EQ(w->focusFindings(), std::vector<int>{row});
    int focus = 0;
    for (const auto& o : w->scene()->objects) {
      focus += o.focus ? 1 : 0;
    }
    EXPECT_EQ(focus, 1);

    // Off the lungs (the mediastinum at the body's centre): refused, nothing added.
    const Vec3 centre = w->dataset()->geometry().indexToLps(Vec3{127.5, 127.5, 40.0});
    w->moveCursorTo(centre);
    QTest::mouseClick(&axial, Qt::LeftButton, Qt::ShiftModifier, widgetPoint(axial, centre));
    ASSERT_TRUE(waitFor([&] { return !refused.isEmpty() && !ws.window.busy(); }));
    EXPECT_TRUE(refused.contains("outside the lungs")) << refused.toStdString();
    EXPECT_EQ(panel->model().rowCount(), detected + 1);

    // Redraw finding 0's long axis: its far end dragged 12 px along the screen's x.
    panel->select({0});
    ws.plugin->goToFinding(0);
    ASSERT_TRUE(waitFor([&] { return !ws.window.busy(); }));
    findingId = panel->model().reportedAt(0).id;
    ASSERT_EQ(axial.measureLines().size(), 2U);
    ASSERT_EQ(axial.visibleMeasureLines().size(), 2U) << "the axes' slice is shown";
    const Vec3 cursorBefore = ws.window.cursor()->position();
    const Diameter before = panel->model().reportedAt(0).long_axis;
    const QPoint grab = widgetPoint(axial, before.to_lps);
    const QPoint drop = grab + QPoint(12, 0);
    QTest::mousePress(&axial, Qt::LeftButton, {}, grab);
    QTest::mouseMove(&axial, drop);
    QTest::mouseRelease(&axial, Qt::LeftButton, {}, drop);
    const reading::FindingDecision edited = panel->model().reading().decisionOf(findingId);
    ASSERT_TRUE(edited.long_axis.has_value()) << "the drag did not reach the reading";
    redrawn = *edited.long_axis;
    const QPointF uv = axial.widgetToSlice(QPointF(drop));
    const Vec3 expected = views::SliceCursor::pixelToLps(axial.frame(), uv.x(), uv.y());
    EXPECT_LT(norm(redrawn.to_lps - expected),
              1e-6 + std::abs(views::distanceFromPlane(axial.frame(), before.to_lps)));
    EXPECT_EQ(redrawn.from_lps, before.from_lps);
    EXPECT_NEAR(redrawn.length_mm, norm(redrawn.to_lps - redrawn.from_lps), 1e-9);
    EXPECT_GT(std::abs(redrawn.length_mm - before.length_mm), 1.0);
    EXPECT_EQ(ws.window.cursor()->position(), cursorBefore)
        << "a drag of an endpoint moved the cursor";
    EXPECT_TRUE(
        panel->model().index(0, FindingsModel::Axes).data().toString().contains("(edited)"));
    EXPECT_NEAR(panel->model().reportedAt(0).long_axis.length_mm, redrawn.length_mm, 1e-9);
  }
  // On disk: the added nodule and the redrawn axis.
  const reading::Reading onDisk = reading::loadReading(uid, data.path() / "idv");
  ASSERT_EQ(onDisk.addedNodules().size(), 1U);
  ASSERT_TRUE(onDisk.decisionOf(findingId).long_axis.has_value());
  EXPECT_NEAR(onDisk.decisionOf(findingId).long_axis->length_mm, redrawn.length_mm, 1e-6);
  {
    Workstation ws;
    ASSERT_EQ(open(ws), detected);
    ASSERT_TRUE(waitFor([&] { return !ws.window.busy(); }));
    FindingsPanel* panel = ws.plugin->findingsPanel();
    ASSERT_EQ(panel->model().rowCount(), detected + 1);
    EXPECT_EQ(panel->model().reportedAt(detected).id, "A01");
    EXPECT_NEAR(panel->model().reportedAt(0).long_axis.length_mm, redrawn.length_mm, 1e-6);
    panel->select({detected});
    EXPECT_EQ(ws.plugin->workspace()->focusFindings(), std::vector<int>{detected});
  }
}

// File > Export report on a CT opened from DICOM files: the accepted finding in the SR with the
// table's axes, its SEG and HTML beside it; an export into a folder that holds files, or of a
// dataset not loaded from DICOM, writes nothing and says why.
TEST(ImportancePlugin, ExportReportWritesTheAcceptedNoduleOfADicomSeries) {
  test::TempDir dir("report-export");
  const DataHome data("report-export-data");
  phantoms::writeThorax(demoPhantom(), dir / "ct");
  Workstation ws;
  int detected = -1;
  QObject::connect(ws.plugin, &ImportancePlugin::detectionFinished, [&](int n) { detected = n; });
  ws.window.openPath(QString::fromStdString((dir / "ct").string()));
  ASSERT_TRUE(waitFor([&] { return detected >= 0 && !ws.window.busy(); }));
  ASSERT_GE(detected, 2);
  ASSERT_NE(ws.window.dataset()->source, nullptr);
  FindingsPanel* panel = ws.plugin->findingsPanel();
  panel->decideSelected(reading::Decision::Accepted);  // the first finding, selected on arrival
  for (int r = 1; r < detected; ++r) {
    panel->select({r});
    panel->decideSelected(reading::Decision::Rejected);
  }
  QString exported;
  QString failed;
  QObject::connect(ws.plugin, &ImportancePlugin::reportExported,
                   [&](const QString& f) { exported = f; });
  QObject::connect(ws.plugin, &ImportancePlugin::reportFailed,
                   [&](const QString& why) { failed = why; });
  const std::filesystem::path out = dir / "report";
  ws.plugin->exportReport(out);
  ASSERT_TRUE(
      waitFor([&] { return (!exported.isEmpty() || !failed.isEmpty()) && !ws.window.busy(); }));
  ASSERT_TRUE(failed.isEmpty()) << failed.toStdString();
  for (const char* f : {"sr.dcm", "seg.dcm", "report.html"}) {
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
  }
  const dicom::ReadReport sr = dicom::readMeasurementReport(out / "sr.dcm");
  ASSERT_EQ(sr.nodules.size(), 1U);
  const Finding first = panel->model().reportedAt(0);
  EXPECT_EQ(sr.nodules[0].tracking_id, first.id);
  EXPECT_NEAR(sr.nodules[0].long_axis_mm, first.long_axis.length_mm, 0.05);
  EXPECT_NEAR(sr.nodules[0].short_axis_mm, first.short_axis.length_mm, 0.05);
  EXPECT_EQ(sr.source_series_uid, ws.window.dataset()->series_uid);

  // Again into the same folder: refused, the first report untouched.
  const auto written = std::filesystem::last_write_time(out / "sr.dcm");
  exported.clear();
  ws.plugin->exportReport(out);
  ASSERT_TRUE(waitFor([&] { return !failed.isEmpty() && !ws.window.busy(); }));
  EXPECT_TRUE(exported.isEmpty());
  EXPECT_EQ(std::filesystem::last_write_time(out / "sr.dcm"), written);

  // The demo phantom has no DICOM series to reference.
  failed.clear();
  ws.plugin->setAutoDetect(false);
  ws.window.setDataset(thoraxDemo());
  ws.plugin->exportReport(dir / "report-demo");
  EXPECT_TRUE(failed.contains("not loaded from DICOM")) << failed.toStdString();
  EXPECT_FALSE(std::filesystem::exists(dir / "report-demo"));
}

TEST(ImportancePlugin, GlobalVpimcIsBalancedAgainWhenTheCameraSettlesOnANewView) {
  Workstation ws;
  ASSERT_GT(ws.openThoraxAndWait(), 0);
  ImportanceWorkspace* w = ws.plugin->workspace();
  auto* mode = ws.plugin->renderingPanel()->findChild<QComboBox*>("compositingMode");
  auto* status = ws.plugin->renderingPanel()->findChild<QLabel*>("vpimcStatus");
  ASSERT_NE(status, nullptr);
  EXPECT_TRUE(status->isHidden());
  // The camera settled first (the best view's fly-to ends on a full frame): on a loaded machine
  // the balance could otherwise start mid-flight and run again, warm, when the flight ends.
  ASSERT_TRUE(waitFor([&] { return !ws.window.busy() && w->view3d().showsFinalFrame(); }));
  mode->setCurrentIndex(mode->findText("VPImC global"));
  // The balance renders up to 40 times on the chest: on a loaded 2-core machine that can take
  // more than the usual minute (a hang guard, not a time limit).
  constexpr int kBalanceMs = 240000;
  ASSERT_TRUE(
      waitFor([&] { return !ws.window.busy() && w->view3d().showsFinalFrame(); }, kBalanceMs));
  const importance::BalanceReport first = ws.plugin->lastBalance();
  EXPECT_FALSE(first.warm_start);
  EXPECT_FALSE(first.scales.empty());
  EXPECT_TRUE(status->text().contains("cold")) << status->text().toStdString();
  // A new view: once its full frame is shown, the balance runs again from the last scales.
  w->view3d().setCamera(w->view3d().camera().orbited(0.7));
  ASSERT_TRUE(waitFor(
      [&] {
        return !ws.window.busy() && w->view3d().showsFinalFrame() &&
               ws.plugin->lastBalance().warm_start;
      },
      kBalanceMs));
  const importance::BalanceReport& again = ws.plugin->lastBalance();
  EXPECT_TRUE(status->text().contains("warm")) << status->text().toStdString();
  EXPECT_TRUE(std::isfinite(again.residual));
  EXPECT_LT(again.iterations, first.iterations);  // no per-object renders, no scale-up
  EXPECT_NE(again.scales, first.scales);
  // Back to DVR: no balance, the status hidden.
  mode->setCurrentIndex(mode->findText("DVR"));
  EXPECT_TRUE(status->isHidden());
}

// The panel's "labels": each focus finding labelled in the 3D view with its id, long axis and
// probability, placed again when the camera moves, never crossing; off again: none.
TEST(ImportancePlugin, FindingLabelsInThe3dViewFollowTheSelectionAndTheCamera) {
  Workstation ws;
  const int detected = ws.openThoraxAndWait();
  ASSERT_GE(detected, 3);
  ImportanceWorkspace* w = ws.plugin->workspace();
  auto* labels = ws.plugin->renderingPanel()->findChild<QCheckBox*>("labels");
  ASSERT_NE(labels, nullptr);
  EXPECT_FALSE(labels->isChecked());
  views::View3D& view = w->view3d();
  view.repaint();
  EXPECT_TRUE(view.labels().empty());
  labels->setChecked(true);
  EXPECT_TRUE(w->scene()->effects.labels);
  ws.plugin->findingsPanel()->select({0, 1, 2});
  view.repaint();
  ASSERT_EQ(view.labels().size(), 3U);
  const Finding& f0 = w->findings()[0];
  char expected[64];
  std::snprintf(expected, sizeof expected, "%s  %.1f mm  p %.2f", f0.id.c_str(),
                f0.long_axis.length_mm, f0.probability);
  EXPECT_EQ(view.labels()[0].text, expected);
  const auto noCrossing = [&] {
    const auto& l = view.labels();
    for (std::size_t a = 0; a < l.size(); ++a) {
      for (std::size_t b = a + 1; b < l.size(); ++b) {
        if (importance::segmentsCross(
                {l[a].anchor_x, l[a].anchor_y}, {l[a].leader_x, l[a].leader_y},
                {l[b].anchor_x, l[b].anchor_y}, {l[b].leader_x, l[b].leader_y})) {
          return false;
        }
      }
    }
    return true;
  };
  EXPECT_TRUE(noCrossing());
  // The anchor is the finding's centre as the view projects it.
  importance::Camera c = view.camera();
  c.width = view.width();
  c.height = view.height();
  const auto p0 = c.project(f0.center_lps);
  ASSERT_TRUE(p0.has_value());
  EXPECT_LT(std::hypot(view.labels()[0].anchor_x - (*p0)[0], view.labels()[0].anchor_y - (*p0)[1]),
            3.0);
  // A new view: placed again (the best view centres finding 0; the others move).
  const std::vector<importance::PlacedLabel> before = view.labels();
  importance::Camera side = c;
  side.position = c.focal_point + Vec3{norm(c.position - c.focal_point), 0.0, 0.0};
  view.setCamera(side);
  view.repaint();
  ASSERT_EQ(view.labels().size(), 3U);
  double moved = 0.0;
  for (const auto& a : before) {
    for (const auto& b : view.labels()) {
      if (a.text == b.text) {
        moved = std::max(moved, std::hypot(a.anchor_x - b.anchor_x, a.anchor_y - b.anchor_y));
      }
    }
  }
  EXPECT_GT(moved, 10.0);
  EXPECT_TRUE(noCrossing());
  labels->setChecked(false);
  view.repaint();
  EXPECT_TRUE(view.labels().empty());
  ASSERT_TRUE(waitFor([&] { return !ws.window.busy(); }));
}

TEST(ImportancePlugin, ImportanceHaloQualityAndStyleControlsReachTheScene) {
  Workstation ws;
  ASSERT_GT(ws.openThoraxAndWait(), 0);
  ImportanceWorkspace* w = ws.plugin->workspace();
  RenderingPanel* panel = ws.plugin->renderingPanel();
  auto* box = panel->findChild<QWidget*>("detailBox");
  auto* toggle = panel->findChild<QToolButton*>("detailToggle");
  ASSERT_NE(box, nullptr);
  ASSERT_NE(toggle, nullptr);
  EXPECT_TRUE(box->isHidden());  // folded away: the panel's first layout stays as it was
  toggle->click();
  EXPECT_FALSE(box->isHidden());
  const auto focusImportances = [&] {
    std::vector<double> v;
    for (const auto& o : w->scene()->objects) {
      if (o.focus) {
        v.push_back(o.importance);
      }
    }
    return v;
  };
  const auto find = [&](const char* name) {
    auto* b = panel->findChild<QDoubleSpinBox*>(name);
    EXPECT_NE(b, nullptr) << name;
    return b;
  };
  const std::vector<double> before = focusImportances();
  ASSERT_FALSE(before.empty());
  find("focusImportance")->setValue(2.0);
  const std::vector<double> after = focusImportances();
  ASSERT_EQ(after.size(), before.size());
  for (std::size_t i = 0; i < after.size(); ++i) {
    EXPECT_NEAR(after[i], 2.0 * before[i], 1e-9);
  }
  find("bandNearImportance")->setValue(0.8);
  bool nearBand = false;
  for (const auto& o : w->scene()->objects) {
    if (o.source.kind == importance::ObjectSource::Kind::Label &&
        o.source.label == importance::kBandLabel0) {
      EXPECT_DOUBLE_EQ(o.importance, 0.8);
      nearBand = true;
    }
  }
  EXPECT_TRUE(nearBand);
  find("haloWidth")->setValue(9.0);
  EXPECT_DOUBLE_EQ(w->scene()->effects.halo_width_px, 9.0);
  auto* colour = panel->findChild<QComboBox*>("haloColour");
  colour->setCurrentIndex(colour->findText("yellow"));
  EXPECT_DOUBLE_EQ(w->scene()->effects.halo_rgb[2], 0.2);
  find("contourKge")->setValue(2.5);
  find("localMipThreshold")->setValue(-300.0);
  for (const auto& o : w->scene()->objects) {
    if (!o.focus) {
      EXPECT_DOUBLE_EQ(o.contour_kge, 2.5);
      EXPECT_DOUBLE_EQ(o.local_mip_threshold, -300.0);
    }
  }
  // Quality: a finer sample distance reaches the renderer; the indicator says what is shown.
  ASSERT_TRUE(waitFor([&] { return !ws.window.busy() && w->view3d().showsFinalFrame(); }));
  const QImage coarse = w->view3d().image();
  find("sampleDistance")->setValue(0.5);
  EXPECT_DOUBLE_EQ(w->scene()->sample_distance_mm, 0.5);
  ASSERT_TRUE(waitFor([&] { return !ws.window.busy() && w->view3d().showsFinalFrame(); }));
  auto* quality = panel->findChild<QLabel*>("frameQuality");
  EXPECT_EQ(quality->text().toStdString(), "full quality");
  EXPECT_NE(w->view3d().image(), coarse);  // the image follows

  // Visibility of each object in this view against its importance, one row per object.
  auto* table = panel->findChild<QTableWidget*>("visibilityTable");
  ASSERT_NE(table, nullptr);
  panel->findChild<QPushButton*>("measureVisibility")->click();
  ASSERT_TRUE(waitFor([&] { return table->rowCount() > 0 && !ws.window.busy(); }));
  ASSERT_EQ(table->rowCount(), static_cast<int>(w->scene()->objects.size()));
  double visibility = 0.0;
  double importanceShare = 0.0;
  for (int r = 0; r < table->rowCount(); ++r) {
    EXPECT_EQ(table->item(r, 0)->text().toStdString(), w->scene()->objects[r].name);
    importanceShare += table->item(r, 1)->text().chopped(1).toDouble();
    visibility += table->item(r, 2)->text().chopped(1).toDouble();
  }
  EXPECT_NEAR(importanceShare, 100.0, 0.1 * table->rowCount());
  EXPECT_NEAR(visibility, 100.0, 0.1 * table->rowCount());
}

TEST(ImportancePlugin, ModeChangesReachTheRendererAndPickingMovesTheCursor) {
  Workstation ws;
  ASSERT_GT(ws.openThoraxAndWait(), 0);
  ImportanceWorkspace* w = ws.plugin->workspace();
  auto* mode = ws.plugin->renderingPanel()->findChild<QComboBox*>("compositingMode");
  ASSERT_NE(mode, nullptr);
  mode->setCurrentIndex(mode->findText("AImC image space"));
  EXPECT_EQ(w->scene()->compositing, importance::Compositing::AImCImage);
  auto* style = ws.plugin->renderingPanel()->findChild<QComboBox*>("contextStyle");
  style->setCurrentIndex(style->findText("contour"));
  for (const auto& o : w->scene()->objects) {
    if (!o.focus) {
      EXPECT_EQ(o.style, importance::Style::Contour);
    }
  }
  ASSERT_TRUE(waitFor([&] { return !ws.window.busy(); }));
  EXPECT_EQ(w->view3d().imageDownsample(), 1);

  // Slice window presets from the panel (all three viewers) and from the keyboard (one).
  auto* window = ws.plugin->renderingPanel()->findChild<QComboBox*>("sliceWindow");
  ASSERT_NE(window, nullptr);
  window->setCurrentIndex(1);
  for (const auto o : {views::SliceOrientation::Axial, views::SliceOrientation::Coronal,
                       views::SliceOrientation::Sagittal}) {
    EXPECT_EQ(w->slice(o).window().name, "Mediastinum");
  }
  QTest::keyClick(&w->slice(views::SliceOrientation::Coronal), Qt::Key_3);
  EXPECT_EQ(w->slice(views::SliceOrientation::Coronal).window().name, "Bone");
  EXPECT_DOUBLE_EQ(w->slice(views::SliceOrientation::Coronal).window().width, 1800.0);
  auto* maskOpacity = ws.plugin->renderingPanel()->findChild<QSlider*>("maskOpacity");
  maskOpacity->setValue(80);
  EXPECT_DOUBLE_EQ(w->slice(views::SliceOrientation::Axial).labelOpacity(), 0.8);

  // Pick: click where the focus finding's centre projects; the cursor moves onto the finding.
  const Finding f = w->findings()[0];
  importance::Camera cam = w->view3d().camera();
  cam.width = w->view3d().width();
  cam.height = w->view3d().height();
  const auto px = cam.project(f.center_lps);
  ASSERT_TRUE(px.has_value());
  ws.window.cursor()->setPosition(ws.window.cursor()->grid().indexToLps(Vec3{0, 0, 0}));
  bool picked = false;
  QObject::connect(&w->view3d(), &views::View3D::picked, [&] { picked = true; });
  QTest::mouseClick(&w->view3d(), Qt::LeftButton, {},
                    QPoint(static_cast<int>((*px)[0] + 0.5), static_cast<int>((*px)[1] + 0.5)));
  ASSERT_TRUE(waitFor([&] { return picked; }));
  // The first visible focus sample along the ray lies on the finding's near surface.
  EXPECT_LT(norm(ws.window.cursor()->position() - f.center_lps), 0.5 * f.diameter_mm + 3.0);

  // Double-click maximises the axial view; again restores the 2x2 layout.
  QWidget* axial = &w->slice(views::SliceOrientation::Axial);
  QTest::mouseDClick(axial, Qt::LeftButton);
  EXPECT_EQ(w->maximised(), axial);
  EXPECT_FALSE(w->view3d().isVisible());
  QTest::mouseDClick(axial, Qt::LeftButton);
  EXPECT_EQ(w->maximised(), nullptr);
  EXPECT_TRUE(w->view3d().isVisible());
}

// The breast DCE workflow on one analysis of the demo study (the motion-corrected analysis takes
// 13-15 s, so one test walks the whole reading): phases, curves, measures, slice displays, STL,
// the 3D context and the reader's nipple mark.
TEST(ImportancePlugin, BreastDceReading) {
  Workstation ws;
  bool measured = false;
  QObject::connect(ws.plugin, &ImportancePlugin::measuresShown, [&] { measured = true; });
  ws.window.setDataset(breastDemo());
  ASSERT_TRUE(waitFor([&] { return measured; }));
  ImportanceWorkspace* w = ws.plugin->workspace();
  DcePanel* dce = ws.plugin->dcePanel();
  // The tumour mask is the focus, the first post-contrast phase is shown.
  EXPECT_EQ(w->phase(), 1u);
  ASSERT_TRUE(w->scene().has_value());
  EXPECT_TRUE(w->scene()->objects.back().focus);
  EXPECT_EQ(dce->curvePoints(), 6);
  auto* slider = dce->findChild<QSlider*>("phaseSlider");
  ASSERT_NE(slider, nullptr);
  slider->setValue(4);
  EXPECT_EQ(w->phase(), 4u);
  // One lesion per tumour, the first (the larger, washout) focused on opening: the cursor on its
  // centre, its own curve and measurements in the DCE panel.
  LesionsPanel* lesions = ws.plugin->lesionsPanel();
  ASSERT_EQ(lesions->lesionCount(), 2);
  EXPECT_EQ(lesions->selectedLesion(), 0);
  const auto analysis = ws.plugin->dceAnalysis();
  ASSERT_NE(analysis, nullptr);
  const auto& mask0 = *ws.window.dataset()->mask;
  const auto washout = mask0.centroidLps(1);
  ASSERT_TRUE(washout.has_value());
  EXPECT_LT(norm(analysis->lesions[0].measures.center_lps - *washout), 1.0);
  EXPECT_LT(norm(ws.window.cursor()->position() - *washout), 2.0);
  EXPECT_EQ(dce->curveType().toStdString(), "washout");
  auto* label = dce->findChild<QLabel*>("tumourMeasures");
  for (const char* part :
       {"volume", "largest diameter", "to the skin", "to the chest wall", "to the nipple"}) {
    EXPECT_NE(label->text().indexOf(part), -1) << part << ": " << label->text().toStdString();
  }
  // The other lesion: its own kinetics (not one curve over both tumours).
  bool turned = false;
  QObject::connect(ws.plugin, &ImportancePlugin::lesionViewApplied,
                   [&](int l) { turned = l == 1; });
  ws.plugin->goToLesion(1);
  EXPECT_EQ(dce->curveType().toStdString(), "persistent");
  EXPECT_EQ(lesions->selectedLesion(), 1);
  ASSERT_TRUE(waitFor([&] { return turned; }));
  // The slices show the subtraction of the shown phase, and the kinetic map over it: the washout
  // tumour is washout, its subtraction bright.
  const views::SliceViewer& axial = w->slice(views::SliceOrientation::Axial);
  auto* display = dce->findChild<QComboBox*>("sliceDisplay");
  auto* overlay = dce->findChild<QCheckBox*>("kineticMapOverlay");
  ASSERT_NE(display, nullptr);
  ASSERT_NE(overlay, nullptr);
  EXPECT_NE(dce->findChild<QLabel*>("kineticMapLegend")->text().indexOf("washout"), -1);
  display->setCurrentIndex(1);
  overlay->setChecked(true);
  Index3 v;
  const Geometry& g = ws.window.dataset()->geometry();
  ASSERT_TRUE(g.nearestVoxel(g.lpsToIndex(*washout), v));
  const CtVolume& phases0 = *ws.window.dataset()->phases[0];
  const std::size_t at = phases0.offset(v.i, v.j, v.k);  // phase 4 is shown (the slider above)
  const auto& phases = analysis->dce.phases;
  EXPECT_EQ(axial.volume()->data()[at], phases[4]->data()[at] - phases[0]->data()[at]);
  EXPECT_GT(axial.volume()->data()[at], 100);
  // The kinetic map is computed in a job (not on the UI thread); the overlay follows it.
  ASSERT_TRUE(waitFor(
      [&] { return axial.labels() != nullptr && axial.labels() != ws.window.dataset()->mask; }));
  EXPECT_EQ(axial.labels()->label(axial.labels()->voxels().data()[at])->name, "washout");
  display->setCurrentIndex(0);
  overlay->setChecked(false);
  // The motion-corrected phase once analysed (the demo moves between phases).
  ASSERT_FALSE(analysis->motion.empty());
  EXPECT_EQ(axial.volume().get(), analysis->dce.phases[4].get());
  EXPECT_EQ(w->dataset()->phases[4].get(), analysis->dce.phases[4].get());
  EXPECT_EQ(axial.labels().get(), ws.window.dataset()->mask.get());
  // Curve at the cursor on each tumour: its own kinetic type.
  auto* source = dce->findChild<QComboBox*>("curveSource");
  source->setCurrentIndex(1);
  const auto& mask = *ws.window.dataset()->mask;
  for (const auto& [lbl, type] : {std::pair{1, "washout"}, std::pair{2, "persistent"}}) {
    const auto c = mask.centroidLps(static_cast<std::uint16_t>(lbl));
    ASSERT_TRUE(c.has_value());
    w->moveCursorTo(*c);
    ws.plugin->cursorChanged(nullptr);
    EXPECT_EQ(dce->curveType().toStdString(), type) << "tumour " << lbl;
  }
  // STL export through the plugin's job.
  test::TempDir dir("ws-stl");
  QString written;
  QObject::connect(ws.plugin, &ImportancePlugin::surfaceExported,
                   [&](const QString& f) { written = f; });
  ws.plugin->exportSurface(dir / "tumour.stl");
  ASSERT_TRUE(waitFor([&] { return !written.isEmpty(); }));
  EXPECT_GT(std::filesystem::file_size(dir / "tumour.stl"), 84u + 50u * 100u);
  EXPECT_NE(ws.window.statusText().indexOf("triangles"), -1);

  // The DCE dock's 3D context: the early subtraction (a second volume the breast samples) or the
  // subtraction in kinetic colours (an object per kinetic class around the tumour); the reader's
  // nipple mark measures the lesions again, and a mark off the skin is refused with the reason.
  // Back to the first lesion (the washout tumour, label 1) first.
  bool back = false;
  QObject::connect(ws.plugin, &ImportancePlugin::lesionViewApplied, [&](int l) { back = l == 0; });
  ws.plugin->goToLesion(0);
  ASSERT_TRUE(waitFor([&] { return back && !ws.window.busy(); }));
  ASSERT_EQ(w->scene()->volumes.size(), 1U);  // the phase, until asked
  const auto objectNamed = [&](const std::string& n) -> const importance::SceneObject* {
    for (const auto& o : w->scene()->objects) {
      if (o.name == n) {
        return &o;
      }
    }
    return nullptr;
  };

  dce->setContext3d(DceContextKind::Subtraction);
  ASSERT_TRUE(waitFor([&] { return w->scene()->volumes.size() == 2U && !ws.window.busy(); }));
  const auto* breast = objectNamed("breast (early subtraction)");
  ASSERT_NE(breast, nullptr);
  EXPECT_EQ(breast->volume, 1);
  EXPECT_EQ(objectNamed("washout enhancement"), nullptr);
  // The subtraction is phase 1 - phase 0 of the motion-corrected study.
  const auto& sub = *std::get<std::shared_ptr<const FloatVolume>>(w->scene()->volumes[1]);
  EXPECT_EQ(sub.data()[at], static_cast<float>(analysis->dce.phases[1]->data()[at] -
                                               analysis->dce.phases[0]->data()[at]));

  dce->setContext3d(DceContextKind::KineticMap);
  ASSERT_TRUE(waitFor([&] { return objectNamed("washout enhancement") != nullptr; }));
  const importance::Scene& scene = *w->scene();
  const auto* washoutContext = objectNamed("washout enhancement");
  EXPECT_EQ(washoutContext->importance, objectNamed("breast")->importance);
  EXPECT_EQ(washoutContext->volume, 1);
  EXPECT_TRUE(scene.objects.back().focus);
  EXPECT_EQ(scene.objects.back().source.label, 1);
  // Tumour voxels are the tumour (label 1); enhancing voxels outside it carry 1 + their class.
  const auto& labels = scene.labels->voxels();
  EXPECT_EQ(labels.data()[at], 1);
  std::size_t outside = 0;
  std::size_t agree = 0;
  ASSERT_TRUE(waitFor([&] { return !ws.window.busy(); }));
  for (std::size_t n = 0; n < labels.voxelCount(); ++n) {
    if (mask.voxels().data()[n] == 0 && labels.data()[n] > 1) {
      ++outside;
      agree += labels.data()[n] >= 2 && labels.data()[n] <= 4 ? 1 : 0;
    }
  }
  EXPECT_GT(outside, 0U);  // the demo's enhancing glandular tissue and vessels
  EXPECT_EQ(agree, outside);
  dce->setContext3d(DceContextKind::Phase);
  EXPECT_EQ(w->scene()->volumes.size(), 1U);

  // The nipple: a skin point 20-30 mm from the found nipple of lesion 0's breast.
  const breast::LesionReport& l0 = analysis->lesions[0];
  const bool left = l0.measures.side == BodySide::Left;
  const Vec3 found = left ? *analysis->anatomy.nipple_left : *analysis->anatomy.nipple_right;
  const double before = *l0.measures.distance_to_nipple_mm;
  std::optional<Vec3> skin;
  for (const Vec3& p : analysis->anatomy.skin) {
    if ((p[0] >= analysis->anatomy.midline_x) == left && norm(p - found) > 20.0 &&
        norm(p - found) < 30.0) {
      skin = p;
      break;
    }
  }
  ASSERT_TRUE(skin.has_value());
  EXPECT_TRUE(ws.plugin->markNippleAt(*skin));
  const auto marked = ws.plugin->dceAnalysis();
  EXPECT_TRUE(left ? marked->anatomy.nipple_left_marked : marked->anatomy.nipple_right_marked);
  EXPECT_GT(std::abs(*marked->lesions[0].measures.distance_to_nipple_mm - before), 1.0);
  EXPECT_NE(lesions->status().indexOf("nipple marked"), -1) << lesions->status().toStdString();
  EXPECT_NE(
      dce->findChild<QLabel*>("tumourMeasures")
          ->text()
          .indexOf(QString::number(*marked->lesions[0].measures.distance_to_nipple_mm, 'f', 1)),
      -1);
  EXPECT_FALSE(ws.plugin->markNippleAt(found + Vec3{0.0, -40.0, 0.0}));  // 40 mm in the air
  EXPECT_NE(lesions->status().indexOf("mm from the skin"), -1) << lesions->status().toStdString();
}

// Cancel in the status bar stops the DCE analysis while it registers the phases (its progress
// moves with the registration's iterations), and the Lesions dock says so.
TEST(ImportancePlugin, TheDceAnalysisCanBeCancelledWhileItRegisters) {
  Workstation ws;
  QString ended;
  QObject::connect(&ws.window, &HostWindow::jobFinished,
                   [&](const QString& title, bool ok, const QString& message) {
                     if (title == "Analysing the DCE study") {
                       ended = ok ? QStringLiteral("done") : message;
                     }
                   });
  ws.window.setDataset(breastDemo());
  auto* bar = ws.window.findChild<QProgressBar*>("jobProgress");
  auto* cancel = ws.window.findChild<QPushButton*>("cancelJob");
  ASSERT_NE(bar, nullptr);
  ASSERT_NE(cancel, nullptr);
  // Wait until the analysis reports from inside the registration (0 < progress < 60%).
  ASSERT_TRUE(waitFor([&] {
    return ws.window.statusText().indexOf("Analysing the DCE study") != -1 && bar->value() > 0 &&
           bar->value() < 60;
  }));
  const int at = bar->value();
  const auto clicked = std::chrono::steady_clock::now();
  cancel->click();
  ASSERT_TRUE(waitFor([&] { return !ended.isEmpty(); }));
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - clicked).count();
  std::printf("DCE analysis cancelled at %d%%, ended %.0f ms after the click\n", at, ms);
  EXPECT_EQ(ended.toStdString(), "cancelled");
  EXPECT_EQ(ws.plugin->dceAnalysis(), nullptr);
  EXPECT_NE(ws.plugin->lesionsPanel()->status().indexOf("cancelled"), -1);
}

TEST(ImportancePlugin, AJobForAnOlderDatasetIsDropped) {
  Workstation ws;
  int detected = -1;
  QObject::connect(ws.plugin, &ImportancePlugin::detectionFinished, [&](int n) { detected = n; });
  bool detectionEnded = false;
  QObject::connect(&ws.window, &HostWindow::jobFinished,
                   [&](const QString& title, bool, const QString&) {
                     detectionEnded = detectionEnded || title == "Detecting nodules";
                   });
  ws.window.setDataset(thoraxDemo());  // detection starts ...
  ws.window.setDataset(breastDemo());  // ... and the dataset changes before it ends
  // The detection's done() has run when its job reports the end; the breast analysis queued
  // behind it is not what this test is about: cancel it rather than wait its 15 s.
  ASSERT_TRUE(waitFor([&] { return detectionEnded; }));
  ws.window.findChild<QPushButton*>("cancelJob")->click();
  ASSERT_TRUE(waitFor([&] { return !ws.window.busy(); }));
  EXPECT_EQ(detected, -1);
  EXPECT_TRUE(ws.plugin->workspace()->findings().empty());
  EXPECT_EQ(ws.window.dataset()->modality, "MR");
}

}  // namespace
