// The reading file (decisions.json) of one series: {"kind": "idv-reading", "version": 1,
// "series_uid", "decisions": [{"finding_id", "decision", "note", "long_axis", "short_axis"}],
// "added_nodules": [finding objects as in findings.json]}; axes in LPS mm. Kept in the user's
// data folder, one folder per series, never beside the DICOM files (PACS exports are read-only).
// Written atomically: a failed write leaves the previous file as it was.
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "idv/reading/Reading.h"

namespace idv::reading {

nlohmann::json readingToJson(const Reading& r);
/// Throws InputError naming `source` and the problem.
Reading readingFromJson(const nlohmann::json& j, const std::string& source);

/// Throws InputError naming the file when it cannot be read, parsed or written.
Reading readReadingFile(const std::filesystem::path& file);
void writeReadingFile(const std::filesystem::path& file, const Reading& r);

/// The user's data folder for idv: $XDG_DATA_HOME/idv, else ~/.local/share/idv.
std::filesystem::path userDataDirectory();
/// <data>/readings/<series uid>/decisions.json (the UID's characters are digits and dots; any
/// other character is replaced, so a UID never leaves the folder).
std::filesystem::path readingFileFor(const std::string& series_uid,
                                     const std::filesystem::path& data_dir = userDataDirectory());

/// The series' reading from its file, or an empty reading when there is none yet.
Reading loadReading(const std::string& series_uid,
                    const std::filesystem::path& data_dir = userDataDirectory());

}  // namespace idv::reading
