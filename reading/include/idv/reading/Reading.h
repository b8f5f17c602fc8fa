// A radiologist's reading of one series: per detected finding a decision (accepted, rejected,
// uncertain, or not yet decided), a free-text note and axes the reader redrew (endpoints in
// LPS mm), plus the nodules the reader added that the detector missed. Data only, no Qt:
// the Findings dock and `idv report` both drive it. What enters a report comes from here.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "idv/core/Finding.h"

namespace idv::reading {

enum class Decision { Pending, Accepted, Rejected, Uncertain };

std::string_view toString(Decision d);
/// Parses what toString() writes; nullopt for anything else.
std::optional<Decision> decisionFromString(std::string_view s);

/// The reader's word on one finding.
struct FindingDecision {
  Decision decision = Decision::Pending;
  std::string note;
  std::optional<Diameter> long_axis;   ///< redrawn by the reader (mm, LPS endpoints)
  std::optional<Diameter> short_axis;  ///< redrawn by the reader
};

class Reading {
 public:
  Reading() = default;
  explicit Reading(std::string series_uid) : series_uid_(std::move(series_uid)) {}

  [[nodiscard]] const std::string& seriesUid() const { return series_uid_; }

  /// The decision on a finding (Pending when none was recorded).
  [[nodiscard]] FindingDecision decisionOf(const std::string& finding_id) const;
  void decide(const std::string& finding_id, Decision d);
  void setNote(const std::string& finding_id, std::string note);
  /// The reader's axes; the length is recomputed from the endpoints. Throws InputError when the
  /// endpoints coincide or are not finite.
  void editLongAxis(const std::string& finding_id, const Vec3& from_lps, const Vec3& to_lps);
  void editShortAxis(const std::string& finding_id, const Vec3& from_lps, const Vec3& to_lps);

  /// Adds a nodule the reader marked (its id is set to A01, A02, ... and returned); it counts as
  /// accepted.
  std::string addNodule(Finding f);
  /// Removes an added nodule; false when there is none with that id.
  bool removeAddedNodule(const std::string& id);
  [[nodiscard]] const std::vector<Finding>& addedNodules() const { return added_; }
  [[nodiscard]] const std::map<std::string, FindingDecision>& decisions() const {
    return decisions_;
  }

  /// Throws InputError when the reading belongs to another series or names a finding that the
  /// list does not hold (a reading file of another detection run).
  void checkAgainst(const std::string& series_uid, const std::vector<Finding>& findings) const;

  // Restored from a reading file (ReadingJson.h).
  void restoreDecision(const std::string& finding_id, FindingDecision d);
  void restoreAddedNodule(Finding f);

 private:
  FindingDecision& entry(const std::string& finding_id);

  std::string series_uid_;
  std::map<std::string, FindingDecision> decisions_;
  std::vector<Finding> added_;
};

/// A finding as a report carries it: the reader's axes in place of the detector's, the note.
struct ReportedFinding {
  Finding finding;
  std::string note;
  bool added_by_reader = false;
  bool axes_edited = false;
};

/// The findings a report's measurements carry: accepted detections and the added nodules, in
/// list order.
std::vector<ReportedFinding> reportedFindings(const std::vector<Finding>& detected,
                                              const Reading& r);
/// Findings marked uncertain: listed in the human-readable report, never in the SR.
std::vector<ReportedFinding> uncertainFindings(const std::vector<Finding>& detected,
                                               const Reading& r);

}  // namespace idv::reading
