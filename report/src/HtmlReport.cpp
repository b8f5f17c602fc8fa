#include "idv/report/HtmlReport.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace idv::report {
namespace {

std::string mm(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

std::string findingRow(const reading::ReportedFinding& r, const reading::NoduleCategory* c) {
  const Finding& f = r.finding;
  std::ostringstream o;
  o << "<tr><td>" << escapeHtml(f.id) << "</td><td>" << toString(f.type) << "</td><td>"
    << toString(f.side) << "</td><td>";
  if (f.long_axis.length_mm > 0.0) {
    o << mm(f.long_axis.length_mm) << " &times; " << mm(f.short_axis.length_mm) << " (mean "
      << mm(reading::roundedMeanDiameter(f.long_axis, f.short_axis)) << ")";
    if (r.axes_edited) {
      o << " <em>edited</em>";
    }
  } else {
    o << "&ndash;";
  }
  o << "</td><td>" << (f.volume_mm3 > 0.0 ? std::to_string(std::lround(f.volume_mm3)) : "&ndash;")
    << "</td><td>";
  if (f.solid_long_axis.length_mm > 0.0) {
    o << mm(f.solid_long_axis.length_mm) << " &times; " << mm(f.solid_short_axis.length_mm);
  } else {
    o << "&ndash;";
  }
  o << "</td><td>" << toString(f.attachment) << "</td><td>"
    << (r.added_by_reader ? std::string("added by the reader") : mm(100.0 * f.probability) + " %")
    << "</td><td>" << (c != nullptr ? std::string(toString(c->category)) : "") << "</td><td>"
    << escapeHtml(r.note) << "</td></tr>\n";
  return o.str();
}

}  // namespace

std::string escapeHtml(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (const char ch : s) {
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += ch;
    }
  }
  return out;
}

std::string htmlReport(const HtmlReportContent& c) {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
    << "<title>Lung nodule report " << escapeHtml(c.patient_id) << "</title>\n"
    << "<style>body{font-family:sans-serif;max-width:60em;margin:2em auto}"
       "table{border-collapse:collapse}td,th{border:1px solid #999;padding:.3em .6em}"
       "th{background:#eee}.suggestion{border:2px solid #c80;padding:.6em;background:#fff8e8}"
       "figure{display:inline-block;margin:.5em}figcaption{font-size:90%}</style>\n"
    << "</head><body>\n<h1>Lung nodule report</h1>\n<p>Patient " << escapeHtml(c.patient_name)
    << " (" << escapeHtml(c.patient_id) << "), series " << escapeHtml(c.series_description)
    << " <code>" << escapeHtml(c.series_uid) << "</code></p>\n";
  if (c.pre_read) {
    o << "<p class=\"suggestion\"><strong>Automatic pre-read, not reviewed by a reader.</strong> "
         "The reported nodules are idv's detections above its operating point; a radiologist "
         "confirms, rejects or adds to them in the workstation before this is a report.</p>\n";
  }
  o << "<div class=\"suggestion\"><strong>Suggested Lung-RADS v2022 category (baseline "
       "screening): "
    << toString(c.lung_rads.category) << "</strong> &ndash; " << escapeHtml(c.lung_rads.management)
    << ".<br><small>A suggestion from the nodules' types and sizes only; calcification, fat, "
       "perifissural and endobronchial nodules, 4X features and comparison with prior scans are "
       "the radiologist's call.</small></div>\n";
  o << "<h2>Reported nodules (" << c.reported.size() << ")</h2>\n";
  if (c.reported.empty()) {
    o << "<p>No lung nodule reported.</p>\n";
  } else {
    o << "<table><tr><th>ID</th><th>Type</th><th>Side</th><th>Long &times; short axis "
         "(mm)</th><th>Volume (mm&sup3;)</th><th>Solid component (mm)</th><th>Attachment</th>"
         "<th>Detection</th><th>Lung-RADS</th><th>Note</th></tr>\n";
    for (std::size_t n = 0; n < c.reported.size(); ++n) {
      o << findingRow(c.reported[n],
                      n < c.lung_rads.nodules.size() ? &c.lung_rads.nodules[n] : nullptr);
    }
    o << "</table>\n<h2>Key images</h2>\n";
    for (std::size_t n = 0; n < c.key_images.size() && n < c.reported.size(); ++n) {
      o << "<figure><img src=\"" << escapeHtml(c.key_images[n]) << "\" width=\"320\" alt=\"axial "
        << escapeHtml(c.reported[n].finding.id) << "\"><figcaption>"
        << escapeHtml(c.reported[n].finding.id)
        << ", axial, lung window; long axis yellow, short axis cyan</figcaption></figure>\n";
    }
  }
  if (!c.view_image.empty()) {
    o << "<figure><img src=\"" << escapeHtml(c.view_image)
      << "\" width=\"400\" alt=\"importance-driven view\"><figcaption>Importance-driven view "
         "(anterior): the reported nodules seen through a conical cut-away</figcaption></figure>\n";
  }
  if (!c.uncertain.empty()) {
    o << "<h2>Uncertain findings (not in the structured report)</h2>\n<table><tr><th>ID</th>"
         "<th>Type</th><th>Side</th><th>Long &times; short axis (mm)</th><th>Volume "
         "(mm&sup3;)</th><th>Solid component (mm)</th><th>Attachment</th><th>Detection</th>"
         "<th></th><th>Note</th></tr>\n";
    for (const auto& u : c.uncertain) {
      o << findingRow(u, nullptr);
    }
    o << "</table>\n";
  }
  o << "<p><small>Measurements: long axis and the longest perpendicular short axis on the axial "
       "slice of largest extent, from the nodule's segmentation unless edited by the reader; "
       "volume from the segmentation. Written by idv.</small></p>\n</body></html>\n";
  return o.str();
}

}  // namespace idv::report
