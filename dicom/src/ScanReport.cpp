#include "idv/dicom/ScanReport.h"

#include <algorithm>
#include <sstream>

#include "idv/core/Errors.h"
#include "idv/dicom/SeriesLoader.h"

namespace idv::dicom {

using nlohmann::json;

namespace {

const char* kHidden = "(hidden; --keep-phi shows it)";

json seriesJson(const SeriesInfo& s) {
  json j;
  j["series_uid"] = s.series_uid;
  j["modality"] = s.modality;
  j["description"] = s.description;
  j["series_number"] = s.series_number;
  j["date"] = s.date;
  j["images"] = s.images.size();
  j["frames"] = s.frameCount();
  j["localizers"] = s.localizers.size();
  j["other_objects"] = s.others.size();
  j["other_images"] = s.other_images.size();
  json reasons = json::array();
  for (const OtherImage& o : s.other_images) {
    if (std::find(reasons.begin(), reasons.end(), o.reason) == reasons.end()) {
      reasons.push_back(o.reason);
    }
  }
  j["other_images_why"] = reasons;
  j["stacks"] = s.stacks.size();
  json warnings = s.warnings;
  if (!s.stacks.empty()) {
    try {
      const SeriesLayout layout = describeLayout(s, 0);
      const Geometry& g = layout.geometry;
      j["size"] = {g.size().x, g.size().y, g.size().z};
      j["spacing"] = g.spacing();
      j["origin"] = g.origin();
      j["direction"] = g.direction();
      if (layout.phase_times_s.size() > 1) {
        json phases = json::array();
        for (std::size_t p = 0; p < layout.phase_times_s.size(); ++p) {
          phases.push_back({{"index", p + 1}, {"time_s", layout.phase_times_s[p]}});
        }
        j["phases"] = phases;
        j["phase_key"] = layout.phase_key;
      }
      for (const auto& w : layout.warnings) {
        warnings.push_back(w);
      }
    } catch (const InputError& e) {
      j["error"] = e.what();
    }
  }
  j["warnings"] = warnings;
  return j;
}

}  // namespace

json scanToJson(const ScanResult& scan, bool keepPhi) {
  json j;
  j["root"] = scan.root.string();
  j["from_dicomdir"] = scan.from_dicomdir;
  j["files_seen"] = scan.files_seen;
  j["dicom_files"] = scan.dicom_files;
  j["non_dicom_skipped"] = scan.non_dicom_skipped;
  j["unreadable"] = scan.unreadable;
  j["warnings"] = scan.warnings;
  json patients = json::array();
  json flat = json::array();
  for (const PatientInfo& p : scan.patients) {
    json pj;
    pj["patient_id"] = keepPhi ? p.patient_id : kHidden;
    pj["patient_name"] = keepPhi ? p.patient_name : kHidden;
    json studies = json::array();
    for (const StudyInfo& st : p.studies) {
      json sj;
      sj["study_uid"] = st.study_uid;
      sj["date"] = st.date;
      sj["description"] = st.description;
      json series = json::array();
      for (const SeriesInfo& se : st.series) {
        series.push_back(seriesJson(se));
        flat.push_back(series.back());
      }
      sj["series"] = series;
      studies.push_back(sj);
    }
    pj["studies"] = studies;
    patients.push_back(pj);
  }
  j["patients"] = patients;
  j["series"] = flat;
  json groups = json::array();
  for (const auto& group : findPhaseSeriesGroups(scan)) {
    json g = json::array();
    for (const SeriesInfo* s : group) {
      g.push_back(s->series_uid);
    }
    groups.push_back(g);
  }
  j["dce_phase_series"] = groups;
  return j;
}

std::string scanToText(const ScanResult& scan, bool keepPhi) {
  const json j = scanToJson(scan, keepPhi);
  std::ostringstream os;
  os << scan.root.string() << ": " << scan.dicom_files << " DICOM files";
  if (scan.from_dicomdir) {
    os << " (from DICOMDIR)";
  }
  os << ", " << scan.non_dicom_skipped << " other files skipped, " << scan.unreadable
     << " unreadable\n";
  for (const auto& w : scan.warnings) {
    os << "  warning: " << w << "\n";
  }
  for (const auto& p : j["patients"]) {
    os << "patient " << p["patient_id"].get<std::string>() << "  "
       << p["patient_name"].get<std::string>() << "\n";
    for (const auto& st : p["studies"]) {
      os << "  study " << st["study_uid"].get<std::string>() << "  "
         << st["date"].get<std::string>() << "  " << st["description"].get<std::string>() << "\n";
      for (const auto& se : st["series"]) {
        os << "    series " << se["series_number"] << " " << se["modality"].get<std::string>()
           << "  " << se["description"].get<std::string>() << "  ["
           << se["series_uid"].get<std::string>() << "]\n";
        os << "      " << se["images"] << " images, " << se["frames"] << " frames";
        if (se.contains("size")) {
          os << ", grid " << se["size"][0] << "x" << se["size"][1] << "x" << se["size"][2] << " at "
             << se["spacing"][0].get<double>() << " x " << se["spacing"][1].get<double>() << " x "
             << se["spacing"][2].get<double>() << " mm";
        }
        if (se["localizers"].get<int>() > 0) {
          os << ", " << se["localizers"] << " localizer(s) apart";
        }
        if (se["other_images"].get<int>() > 0) {
          os << ", " << se["other_images"] << " other image(s) apart, not a volume";
        }
        if (se.contains("phases")) {
          os << ", " << se["phases"].size() << " phases by " << se["phase_key"].get<std::string>();
        }
        os << "\n";
        if (se.contains("error")) {
          os << "      error: " << se["error"].get<std::string>() << "\n";
        }
        for (const auto& w : se["warnings"]) {
          os << "      warning: " << w.get<std::string>() << "\n";
        }
        for (const auto& why : se["other_images_why"]) {
          os << "      other images: " << why.get<std::string>() << "\n";
        }
      }
    }
  }
  for (const auto& g : j["dce_phase_series"]) {
    os << "DCE acquisition in " << g.size() << " phase series\n";
  }
  return os.str();
}

}  // namespace idv::dicom
