// The importance-driven plugin in the real host window (offscreen): detection on the demo CT
// fills the findings table and focuses the first finding (cursor at its centre, 3D view turned
// to its best view); selecting findings changes the focus; "next finding" walks the table; a
// mode change in the rendering panel reaches the renderer; a click in the 3D view on a finding
// moves the cursor onto it; a double-click maximises a view. Breast DCE demo: the phase slider
// switches the phase, curves have their kinetic type, measurements and the STL export work.
#include <gtest/gtest.h>

#include <QComboBox>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSlider>
#include <QTableView>
#include <QTest>

#include "QtWait.h"
#include "TestSupport.h"
#include "idv/plugin/DatasetSources.h"
#include "idv/plugin/HostWindow.h"
#include "idv/plugin/ImportancePlugin.h"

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
    QObject::connect(plugin, &ImportancePlugin::detectionFinished, [&](int n) { detected = n; });
    QObject::connect(plugin, &ImportancePlugin::bestViewApplied, [&](int f) { bestView = f; });
    window.setDataset(std::move(dataset));
    EXPECT_TRUE(waitFor([&] { return detected >= 0 && bestView >= 0 && !window.busy(); }));
    EXPECT_EQ(bestView, 0);
    return detected;
  }
};

TEST(ImportancePlugin, DetectionFocusesTheFirstFindingAndSelectionChangesTheFocus) {
  Workstation ws;
  const int detected = ws.openThoraxAndWait();
  ASSERT_GE(detected, 3);
  ImportanceWorkspace* w = ws.plugin->workspace();
  const std::vector<Finding>& f = w->findings();
  // The first finding is the focus, the cursor sits on its centre.
  EXPECT_EQ(w->focusFindings(), std::vector<int>{0});
  EXPECT_LT(norm(ws.window.cursor()->position() - f[0].center_lps), 1e-6);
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
  EXPECT_LT(norm(ws.window.cursor()->position() - f[static_cast<std::size_t>(sel[0])].center_lps),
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

// The reader's decisions: A and the Reject button decide, the note is kept, a rejected finding
// is never the focus even when selected; the reading file lands in the user's data folder (not
// beside the data) and reopening the series restores every decision.
TEST(ImportancePlugin, DecisionsAreSavedPerSeriesAndRestoredOnReopen) {
  test::TempDir data("reading-data");
  ASSERT_EQ(::setenv("XDG_DATA_HOME", data.path().c_str(), 1), 0);
  const std::string uid = "1.2.826.0.1.3680043.8.498.20261217";
  const auto open = [&](Workstation& ws) {
    auto d = thoraxDemo();
    d->series_uid = uid;
    return ws.openThoraxAndWait(d);
  };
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
  ::unsetenv("XDG_DATA_HOME");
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

TEST(ImportancePlugin, BreastDcePhasesCurvesMeasuresAndStl) {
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
  auto* label = dce->findChild<QLabel*>("tumourMeasures");
  EXPECT_NE(label->text().indexOf("Volume"), -1);
  EXPECT_NE(label->text().indexOf("to the chest wall"), -1) << label->text().toStdString();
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
}

TEST(ImportancePlugin, AJobForAnOlderDatasetIsDropped) {
  Workstation ws;
  int detected = -1;
  QObject::connect(ws.plugin, &ImportancePlugin::detectionFinished, [&](int n) { detected = n; });
  ws.window.setDataset(thoraxDemo());  // detection starts ...
  ws.window.setDataset(breastDemo());  // ... and the dataset changes before it ends
  ASSERT_TRUE(waitFor([&] { return !ws.window.busy(); }));
  EXPECT_EQ(detected, -1);
  EXPECT_TRUE(ws.plugin->workspace()->findings().empty());
  EXPECT_EQ(ws.window.dataset()->modality, "MR");
}

}  // namespace
