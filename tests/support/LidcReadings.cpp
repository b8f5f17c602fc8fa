#include "LidcReadings.h"

#include <QFile>
#include <QXmlStreamReader>
#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <tuple>

namespace idv::test {

bool LidcNodule::outlined() const {
  return !rois.empty() &&
         std::all_of(rois.begin(), rois.end(), [](const LidcRoi& r) { return r.edge.size() > 1; });
}

std::vector<LidcNodule> readLidcReadings(const std::filesystem::path& xml) {
  QFile file(QString::fromStdString(xml.string()));
  if (!file.open(QIODevice::ReadOnly)) {
    throw std::runtime_error(xml.string() + ": cannot open the LIDC readings");
  }
  QXmlStreamReader r(&file);
  std::vector<LidcNodule> out;
  int reader = -1;
  LidcNodule* nodule = nullptr;
  LidcRoi* roi = nullptr;
  int x = 0;
  while (!r.atEnd()) {
    r.readNext();
    if (r.isEndElement()) {
      const auto name = r.name();
      if (name == QLatin1String("unblindedReadNodule")) {
        nodule = nullptr;
      } else if (name == QLatin1String("roi")) {
        roi = nullptr;
      }
      continue;
    }
    if (!r.isStartElement()) {
      continue;
    }
    const auto name = r.name();
    if (name == QLatin1String("readingSession")) {
      ++reader;
    } else if (name == QLatin1String("unblindedReadNodule")) {
      out.push_back({});
      nodule = &out.back();
      nodule->reader = reader;
    } else if (nodule != nullptr && name == QLatin1String("noduleID")) {
      nodule->id = r.readElementText().trimmed().toStdString();
    } else if (nodule != nullptr && name == QLatin1String("texture")) {
      nodule->texture = r.readElementText().trimmed().toInt();
    } else if (nodule != nullptr && name == QLatin1String("roi")) {
      nodule->rois.push_back({});
      roi = &nodule->rois.back();
    } else if (roi != nullptr && name == QLatin1String("imageZposition")) {
      roi->z_mm = r.readElementText().trimmed().toDouble();
    } else if (roi != nullptr && name == QLatin1String("inclusion")) {
      roi->inclusion = r.readElementText().trimmed() == QLatin1String("TRUE");
    } else if (roi != nullptr && name == QLatin1String("xCoord")) {
      x = r.readElementText().trimmed().toInt();
    } else if (roi != nullptr && name == QLatin1String("yCoord")) {
      roi->edge.emplace_back(x, r.readElementText().trimmed().toInt());
    }
  }
  if (r.hasError()) {
    throw std::runtime_error(xml.string() + ": " + r.errorString().toStdString());
  }
  return out;
}

std::vector<Index3> lidcVoxels(const LidcNodule& nodule, const Geometry& g) {
  std::set<std::tuple<std::int64_t, std::int64_t, std::int64_t>> in;
  std::set<std::tuple<std::int64_t, std::int64_t, std::int64_t>> out;
  for (const LidcRoi& roi : nodule.rois) {
    const Vec3 at = g.lpsToIndex(Vec3{g.origin()[0], g.origin()[1], roi.z_mm});
    const auto k = static_cast<std::int64_t>(std::llround(at[2]));
    auto& target = roi.inclusion ? in : out;
    // Pixel centres inside the closed outline (even-odd rule), and the outline itself.
    int x0 = roi.edge.front().first;
    int x1 = x0;
    int y0 = roi.edge.front().second;
    int y1 = y0;
    for (const auto& [x, y] : roi.edge) {
      x0 = std::min(x0, x);
      x1 = std::max(x1, x);
      y0 = std::min(y0, y);
      y1 = std::max(y1, y);
      target.insert({x, y, k});
    }
    const std::size_t n = roi.edge.size();
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        bool inside = false;
        for (std::size_t a = 0, b = n - 1; a < n; b = a++) {
          const auto [xa, ya] = roi.edge[a];
          const auto [xb, yb] = roi.edge[b];
          if ((ya > y) != (yb > y) &&
              x < xa + static_cast<double>(xb - xa) * (y - ya) / static_cast<double>(yb - ya)) {
            inside = !inside;
          }
        }
        if (inside) {
          target.insert({x, y, k});
        }
      }
    }
  }
  std::vector<Index3> voxels;
  for (const auto& v : in) {
    if (out.count(v) == 0) {
      const auto [i, j, k] = v;
      if (g.contains(Index3{i, j, k})) {
        voxels.push_back({i, j, k});
      }
    }
  }
  return voxels;
}

}  // namespace idv::test
