// idv-plot: draws columns of a CSV file as a line chart PNG with Qt Charts, offscreen (no
// display needed). One line per distinct value of --series (or one line).
//   idv-plot --csv froc.csv --x fp_per_scan --y sensitivity --series effects
//     --title "FROC" --xlabel "false positives per scan" --ylabel sensitivity --out froc.png
#include <QApplication>
#include <QChart>
#include <QChartView>
#include <QFile>
#include <QLegend>
#include <QLineSeries>
#include <QLogValueAxis>
#include <QScatterSeries>
#include <QTextStream>
#include <QValueAxis>
#include <cstdio>
#include <map>

namespace {

QStringList splitCsv(const QString& line) {
  QStringList out;
  QString cur;
  bool quoted = false;
  for (const QChar c : line) {
    if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      out << cur;
      cur.clear();
    } else {
      cur += c;
    }
  }
  out << cur;
  return out;
}

int fail(const QString& msg) {
  std::fprintf(stderr, "idv-plot: %s\n", msg.toLocal8Bit().constData());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (qEnvironmentVariableIsEmpty("DISPLAY") && qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) {
    qputenv("QT_QPA_PLATFORM", "offscreen");
  }
  QApplication app(argc, argv);
  std::map<QString, QString> opt{
      {"--title", ""}, {"--xlabel", ""}, {"--ylabel", ""}, {"--series", ""}, {"--points", ""}};
  bool logx = false;
  bool scatter = false;
  const QStringList args = app.arguments();
  for (int i = 1; i < args.size(); ++i) {
    if (args[i] == "--logx") {
      logx = true;
    } else if (args[i] == "--scatter") {
      scatter = true;
    } else if (args[i].startsWith("--") && i + 1 < args.size()) {
      opt[args[i]] = args[i + 1];
      ++i;
    } else {
      return fail("unexpected argument " + args[i]);
    }
  }
  for (const char* need : {"--csv", "--x", "--y", "--out"}) {
    if (opt[need].isEmpty()) {
      return fail(QString("missing ") + need +
                  " (usage: idv-plot --csv F --x COL --y COL [--series COL] [--logx] [--scatter] "
                  "--out F.png)");
    }
  }
  QFile f(opt["--csv"]);
  if (!f.open(QIODevice::ReadOnly | QIODevice::Text)) {
    return fail(opt["--csv"] + ": cannot open");
  }
  QTextStream in(&f);
  const QStringList header = splitCsv(in.readLine());
  const int cx = static_cast<int>(header.indexOf(opt["--x"]));
  const int cy = static_cast<int>(header.indexOf(opt["--y"]));
  const int cs = opt["--series"].isEmpty() ? -1 : static_cast<int>(header.indexOf(opt["--series"]));
  if (cx < 0 || cy < 0 || (!opt["--series"].isEmpty() && cs < 0)) {
    return fail(opt["--csv"] + ": no column " +
                (cx < 0   ? opt["--x"]
                 : cy < 0 ? opt["--y"]
                          : opt["--series"]));
  }
  std::map<QString, QXYSeries*> series;
  auto* chart = new QChart();
  double xmin = 1e300;
  double xmax = -1e300;
  double ymin = 1e300;
  double ymax = -1e300;
  int rows = 0;
  while (!in.atEnd()) {
    const QStringList row = splitCsv(in.readLine());
    if (row.size() <= std::max({cx, cy, cs})) {
      continue;
    }
    bool okx = false;
    bool oky = false;
    const double x = row[cx].toDouble(&okx);
    const double y = row[cy].toDouble(&oky);
    if (!okx || !oky || (logx && x <= 0.0)) {
      continue;
    }
    const QString name = cs >= 0 ? row[cs] : opt["--y"];
    QXYSeries*& s = series[name];
    if (s == nullptr) {
      s = scatter ? static_cast<QXYSeries*>(new QScatterSeries())
                  : static_cast<QXYSeries*>(new QLineSeries());
      s->setName(name);
      chart->addSeries(s);
    }
    s->append(x, y);
    xmin = std::min(xmin, x);
    xmax = std::max(xmax, x);
    ymin = std::min(ymin, y);
    ymax = std::max(ymax, y);
    ++rows;
  }
  if (rows == 0) {
    return fail(opt["--csv"] + ": no numeric rows for " + opt["--x"] + ", " + opt["--y"]);
  }
  chart->setTitle(opt["--title"]);
  QAbstractAxis* ax = nullptr;
  if (logx) {
    auto* l = new QLogValueAxis();
    l->setBase(10.0);
    l->setLabelFormat("%g");
    ax = l;
  } else {
    auto* v = new QValueAxis();
    v->setRange(xmin, xmax > xmin ? xmax : xmin + 1.0);
    ax = v;
  }
  ax->setTitleText(opt["--xlabel"].isEmpty() ? opt["--x"] : opt["--xlabel"]);
  auto* ay = new QValueAxis();
  ay->setRange(std::min(0.0, ymin), ymax > 0.0 ? ymax * 1.05 : 1.0);
  ay->setTitleText(opt["--ylabel"].isEmpty() ? opt["--y"] : opt["--ylabel"]);
  chart->addAxis(ax, Qt::AlignBottom);
  chart->addAxis(ay, Qt::AlignLeft);
  for (auto& [name, s] : series) {
    s->attachAxis(ax);
    s->attachAxis(ay);
  }
  chart->legend()->setVisible(series.size() > 1);
  QChartView view(chart);
  view.setRenderHint(QPainter::Antialiasing);
  view.resize(900, 600);
  if (!view.grab().save(opt["--out"], "PNG")) {
    return fail(opt["--out"] + ": cannot write the PNG");
  }
  std::printf("wrote %s (%d points, %zu series)\n", opt["--out"].toLocal8Bit().constData(), rows,
              series.size());
  return 0;
}
