// The human-readable report: one self-contained HTML page (styles inline, key images as files
// beside it) listing the reported nodules with their measurements (mm, mm^3) and notes, the
// uncertain findings apart, and the suggested Lung-RADS v2022 category, labelled a suggestion.
#pragma once

#include <string>
#include <vector>

#include "idv/reading/LungRads.h"
#include "idv/reading/Reading.h"

namespace idv::report {

struct HtmlReportContent {
  std::string patient_id;
  std::string patient_name;
  std::string series_uid;
  std::string series_description;
  std::vector<reading::ReportedFinding> reported;
  std::vector<reading::ReportedFinding> uncertain;
  std::vector<std::string> key_images;  ///< file names beside the page, one per reported nodule
  std::string view_image;               ///< the importance-driven 3D view, or empty
  reading::LungRadsSuggestion lung_rads;
  bool pre_read = false;  ///< an automatic pre-read, not reviewed by a reader
};

/// Text is HTML-escaped (notes and names may hold anything).
std::string htmlReport(const HtmlReportContent& c);

/// &, <, >, " and ' as entities.
std::string escapeHtml(const std::string& s);

}  // namespace idv::report
