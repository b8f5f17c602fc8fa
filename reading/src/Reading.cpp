#include "idv/reading/Reading.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <utility>

#include "idv/core/Errors.h"

namespace idv::reading {
namespace {

constexpr std::array<std::pair<Decision, std::string_view>, 4> kDecisionNames{{
    {Decision::Pending, "pending"},
    {Decision::Accepted, "accepted"},
    {Decision::Rejected, "rejected"},
    {Decision::Uncertain, "uncertain"},
}};

Diameter diameterBetween(const Vec3& a, const Vec3& b) {
  for (std::size_t i = 0; i < 3; ++i) {
    if (!std::isfinite(a[i]) || !std::isfinite(b[i])) {
      throw InputError("an axis endpoint is not a finite position");
    }
  }
  const double length = norm(b - a);
  if (!(length > 1e-6)) {
    throw InputError("an axis needs two distinct endpoints");
  }
  return {a, b, length};
}

ReportedFinding reported(const Finding& f, const FindingDecision& d) {
  ReportedFinding r{f, d.note, false, d.long_axis.has_value() || d.short_axis.has_value()};
  if (d.long_axis) {
    r.finding.long_axis = *d.long_axis;
  }
  if (d.short_axis) {
    r.finding.short_axis = *d.short_axis;
  }
  return r;
}

}  // namespace

std::string_view toString(Decision d) {
  for (const auto& [value, name] : kDecisionNames) {
    if (value == d) {
      return name;
    }
  }
  return "pending";
}

std::optional<Decision> decisionFromString(std::string_view s) {
  for (const auto& [value, name] : kDecisionNames) {
    if (name == s) {
      return value;
    }
  }
  return std::nullopt;
}

FindingDecision Reading::decisionOf(const std::string& finding_id) const {
  const auto it = decisions_.find(finding_id);
  return it == decisions_.end() ? FindingDecision{} : it->second;
}

FindingDecision& Reading::entry(const std::string& finding_id) {
  if (finding_id.empty()) {
    throw InputError("a decision needs a finding id");
  }
  return decisions_[finding_id];
}

void Reading::decide(const std::string& finding_id, Decision d) {
  entry(finding_id).decision = d;
}

void Reading::setNote(const std::string& finding_id, std::string note) {
  entry(finding_id).note = std::move(note);
}

void Reading::editLongAxis(const std::string& finding_id, const Vec3& from_lps,
                           const Vec3& to_lps) {
  entry(finding_id).long_axis = diameterBetween(from_lps, to_lps);
}

void Reading::editShortAxis(const std::string& finding_id, const Vec3& from_lps,
                            const Vec3& to_lps) {
  entry(finding_id).short_axis = diameterBetween(from_lps, to_lps);
}

std::string Reading::addNodule(Finding f) {
  int n = 1;
  const auto taken = [&](const std::string& id) {
    return std::any_of(added_.begin(), added_.end(), [&](const Finding& a) { return a.id == id; });
  };
  char id[16];
  do {
    std::snprintf(id, sizeof id, "A%02d", n++);
  } while (taken(id));
  f.id = id;
  f.label = 0;
  added_.push_back(std::move(f));
  return added_.back().id;
}

bool Reading::removeAddedNodule(const std::string& id) {
  const auto it =
      std::find_if(added_.begin(), added_.end(), [&](const Finding& f) { return f.id == id; });
  if (it == added_.end()) {
    return false;
  }
  added_.erase(it);
  decisions_.erase(id);
  return true;
}

void Reading::checkAgainst(const std::string& series_uid,
                           const std::vector<Finding>& findings) const {
  if (!series_uid_.empty() && !series_uid.empty() && series_uid_ != series_uid) {
    throw InputError("the reading is of series " + series_uid_ + ", not of " + series_uid);
  }
  for (const auto& entry : decisions_) {
    const std::string& id = entry.first;
    const bool detected =
        std::any_of(findings.begin(), findings.end(), [&](const Finding& f) { return f.id == id; });
    const bool added =
        std::any_of(added_.begin(), added_.end(), [&](const Finding& f) { return f.id == id; });
    if (!detected && !added) {
      throw InputError("the reading decides on finding " + id +
                       ", which these findings do not hold");
    }
  }
}

void Reading::restoreDecision(const std::string& finding_id, FindingDecision d) {
  entry(finding_id) = std::move(d);
}

void Reading::restoreAddedNodule(Finding f) {
  if (f.id.empty()) {
    throw InputError("an added nodule needs an id");
  }
  const bool taken =
      std::any_of(added_.begin(), added_.end(), [&](const Finding& a) { return a.id == f.id; });
  if (taken) {
    throw InputError("added nodule " + f.id + " appears twice");
  }
  added_.push_back(std::move(f));
}

std::vector<ReportedFinding> reportedFindings(const std::vector<Finding>& detected,
                                              const Reading& r) {
  std::vector<ReportedFinding> out;
  for (const Finding& f : detected) {
    const FindingDecision d = r.decisionOf(f.id);
    if (d.decision == Decision::Accepted) {
      out.push_back(reported(f, d));
    }
  }
  for (const Finding& f : r.addedNodules()) {
    const FindingDecision d = r.decisionOf(f.id);
    if (d.decision == Decision::Rejected) {
      continue;  // added, then struck out again
    }
    ReportedFinding a = reported(f, d);
    a.added_by_reader = true;
    out.push_back(std::move(a));
  }
  return out;
}

std::vector<ReportedFinding> uncertainFindings(const std::vector<Finding>& detected,
                                               const Reading& r) {
  std::vector<ReportedFinding> out;
  for (const Finding& f : detected) {
    const FindingDecision d = r.decisionOf(f.id);
    if (d.decision == Decision::Uncertain) {
      out.push_back(reported(f, d));
    }
  }
  return out;
}

}  // namespace idv::reading
