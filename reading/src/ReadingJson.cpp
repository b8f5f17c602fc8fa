#include "idv/reading/ReadingJson.h"

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "idv/core/Errors.h"
#include "idv/core/FindingsJson.h"
#include "idv/core/StagedPath.h"

namespace idv::reading {

nlohmann::json readingToJson(const Reading& r) {
  nlohmann::json decisions = nlohmann::json::array();
  for (const auto& [id, d] : r.decisions()) {
    nlohmann::json e = {{"finding_id", id}, {"decision", std::string(toString(d.decision))}};
    if (!d.note.empty()) {
      e["note"] = d.note;
    }
    if (d.long_axis) {
      e["long_axis"] = diameterToJson(*d.long_axis);
    }
    if (d.short_axis) {
      e["short_axis"] = diameterToJson(*d.short_axis);
    }
    decisions.push_back(e);
  }
  nlohmann::json added = nlohmann::json::array();
  for (const Finding& f : r.addedNodules()) {
    added.push_back(findingToJson(f));
  }
  return {{"kind", "idv-reading"},
          {"version", 1},
          {"series_uid", r.seriesUid()},
          {"decisions", decisions},
          {"added_nodules", added}};
}

Reading readingFromJson(const nlohmann::json& j, const std::string& source) {
  if (!j.is_object() || j.value("kind", "") != "idv-reading") {
    throw InputError(source + ": not an idv reading file (\"kind\" is not \"idv-reading\")");
  }
  if (j.value("version", 0) != 1) {
    throw InputError(source + ": reading file version " + std::to_string(j.value("version", 0)) +
                     " is not supported (this idv reads version 1)");
  }
  try {
    Reading r(j.at("series_uid").get<std::string>());
    for (const auto& e : j.value("decisions", nlohmann::json::array())) {
      const std::string id = e.at("finding_id").get<std::string>();
      std::string what = source;
      what += ": decision on " + id;
      const auto decision = decisionFromString(e.at("decision").get<std::string>());
      if (!decision) {
        throw InputError(what + ": \"" + e.at("decision").get<std::string>() +
                         "\" is not pending, accepted, rejected or uncertain");
      }
      FindingDecision d;
      d.decision = *decision;
      d.note = e.value("note", "");
      if (e.contains("long_axis")) {
        d.long_axis = diameterFromJson(e["long_axis"], what + ": long_axis");
      }
      if (e.contains("short_axis")) {
        d.short_axis = diameterFromJson(e["short_axis"], what + ": short_axis");
      }
      r.restoreDecision(id, std::move(d));
    }
    std::size_t n = 0;
    for (const auto& e : j.value("added_nodules", nlohmann::json::array())) {
      r.restoreAddedNodule(findingFromJson(e, source + ": added nodule", n++));
    }
    return r;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source + ": " + e.what());
  }
}

Reading readReadingFile(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) {
    throw InputError(file.string() + ": cannot open the reading file");
  }
  try {
    return readingFromJson(nlohmann::json::parse(in), file.string());
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(file.string() + ": " + e.what());
  }
}

void writeReadingFile(const std::filesystem::path& file, const Reading& r) {
  std::error_code ec;
  std::filesystem::create_directories(file.parent_path(), ec);
  if (ec) {
    throw InputError(file.parent_path().string() + ": cannot create the folder: " + ec.message());
  }
  StagedPath staged(file);
  {
    std::ofstream out(staged.temp());
    out << readingToJson(r).dump(2) << '\n';
    if (!out) {
      throw InputError(file.string() + ": cannot write the reading file");
    }
  }
  staged.commit();
}

std::filesystem::path userDataDirectory() {
  const char* xdg = std::getenv("XDG_DATA_HOME");
  if (xdg != nullptr && *xdg == '/') {
    return std::filesystem::path(xdg) / "idv";
  }
  const char* home = std::getenv("HOME");
  if (home == nullptr || *home == '\0') {
    throw InputError("neither XDG_DATA_HOME nor HOME is set: no folder for reading files");
  }
  return std::filesystem::path(home) / ".local" / "share" / "idv";
}

std::filesystem::path readingFileFor(const std::string& series_uid,
                                     const std::filesystem::path& data_dir) {
  if (series_uid.empty()) {
    throw InputError("a reading file needs the series instance UID");
  }
  std::string folder = series_uid;
  for (char& c : folder) {
    if ((c < '0' || c > '9') && c != '.') {
      c = '_';
    }
  }
  if (folder.find_first_not_of('.') == std::string::npos) {
    folder = "_" + folder;  // "." or ".." would leave the folder
  }
  return data_dir / "readings" / folder / "decisions.json";
}

Reading loadReading(const std::string& series_uid, const std::filesystem::path& data_dir) {
  const std::filesystem::path file = readingFileFor(series_uid, data_dir);
  if (!std::filesystem::exists(file)) {
    return Reading(series_uid);
  }
  Reading r = readReadingFile(file);
  if (r.seriesUid() != series_uid) {
    throw InputError(file.string() + ": the reading is of series " + r.seriesUid() + ", not of " +
                     series_uid);
  }
  return r;
}

}  // namespace idv::reading
