#include "idv/dicom/net/PacsQuery.h"

#include <memory>

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcuid.h>
#include <dcmtk/dcmnet/scu.h>
#include <nlohmann/json.hpp>

#include "Association.h"
#include "idv/core/Errors.h"

namespace idv::dicom::net {

void echo(const PacsNode& node) {
  Scu scu;
  scu.addPresentationContext(UID_VerificationSOPClass, uncompressedSyntaxes());
  Association a(scu, node);
  const T_ASC_PresentationContextID id = a.context(UID_VerificationSOPClass, "C-ECHO");
  if (const OFCondition c = scu.sendECHORequest(id); c.bad()) {
    fail(node, "C-ECHO", c);
  }
}

namespace {

void checkDate(const std::string& d, const char* what) {
  bool digits = d.size() == 8;
  for (const char c : d) {
    digits = digits && c >= '0' && c <= '9';
  }
  if (!d.empty() && !digits) {
    throw InputError(std::string("query: ") + what + " '" + d + "' is not a date (YYYYMMDD)");
  }
}

std::string text(DcmItem& item, const DcmTagKey& tag) {
  OFString v;
  return item.findAndGetOFStringArray(tag, v).good() ? std::string(v.c_str()) : std::string();
}

int number(DcmItem& item, const DcmTagKey& tag) {
  const std::string v = text(item, tag);
  try {
    return v.empty() ? 0 : std::stoi(v);
  } catch (const std::exception&) {
    return 0;
  }
}

}  // namespace

std::vector<PatientMatch> find(const PacsNode& node, const QueryKeys& keys,
                               ProgressDelegate* progress) {
  checkDate(keys.date_from, "from");
  checkDate(keys.date_to, "to");
  ProgressScope scope(progress, "Querying " + node.label());
  Scu scu;
  scu.addPresentationContext(UID_FINDStudyRootQueryRetrieveInformationModel,
                             uncompressedSyntaxes());
  Association a(scu, node);

  DcmDataset study;
  study.putAndInsertString(DCM_QueryRetrieveLevel, "STUDY");
  study.putAndInsertString(DCM_PatientID, keys.patient_id.c_str());
  study.putAndInsertString(DCM_PatientName, keys.patient_name.c_str());
  study.putAndInsertString(DCM_PatientBirthDate, "");
  study.putAndInsertString(DCM_StudyInstanceUID, keys.study_uid.c_str());
  const std::string range = keys.date_from.empty() && keys.date_to.empty()
                                ? std::string()
                                : keys.date_from + "-" + keys.date_to;
  study.putAndInsertString(DCM_StudyDate, range.c_str());
  study.putAndInsertString(DCM_StudyDescription, "");
  study.putAndInsertString(DCM_AccessionNumber, "");
  study.putAndInsertString(DCM_ModalitiesInStudy, keys.modality.c_str());
  study.putAndInsertString(DCM_NumberOfStudyRelatedInstances, "");
  std::vector<PatientMatch> patients;
  findEach(scu, a, study, "C-FIND (studies)", [&](DcmDataset& d) {
    const std::string id = text(d, DCM_PatientID);
    PatientMatch* p = nullptr;
    for (auto& have : patients) {
      p = have.id == id ? &have : p;
    }
    if (p == nullptr) {
      patients.push_back({id, text(d, DCM_PatientName), text(d, DCM_PatientBirthDate), {}});
      p = &patients.back();
    }
    p->studies.push_back({text(d, DCM_StudyInstanceUID),
                          text(d, DCM_StudyDate),
                          text(d, DCM_StudyDescription),
                          text(d, DCM_AccessionNumber),
                          number(d, DCM_NumberOfStudyRelatedInstances),
                          {}});
  });
  std::size_t total = 0;
  for (const auto& p : patients) {
    total += p.studies.size();
  }
  std::size_t done = 0;
  for (auto& p : patients) {
    for (auto& s : p.studies) {
      DcmDataset series;
      series.putAndInsertString(DCM_QueryRetrieveLevel, "SERIES");
      series.putAndInsertString(DCM_StudyInstanceUID, s.uid.c_str());
      series.putAndInsertString(DCM_SeriesInstanceUID, "");
      series.putAndInsertString(DCM_Modality, keys.modality.c_str());
      series.putAndInsertString(DCM_SeriesNumber, "");
      series.putAndInsertString(DCM_SeriesDescription, "");
      series.putAndInsertString(DCM_NumberOfSeriesRelatedInstances, "");
      findEach(scu, a, series, "C-FIND (series)", [&](DcmDataset& d) {
        s.series.push_back({text(d, DCM_SeriesInstanceUID), text(d, DCM_Modality),
                            text(d, DCM_SeriesDescription), number(d, DCM_SeriesNumber),
                            number(d, DCM_NumberOfSeriesRelatedInstances)});
      });
      scope.update(static_cast<double>(++done) / static_cast<double>(total));
    }
  }
  return patients;
}

nlohmann::json toJson(const std::vector<PatientMatch>& patients) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& p : patients) {
    nlohmann::json studies = nlohmann::json::array();
    for (const auto& s : p.studies) {
      nlohmann::json series = nlohmann::json::array();
      for (const auto& r : s.series) {
        series.push_back({{"uid", r.uid},
                          {"modality", r.modality},
                          {"number", r.number},
                          {"description", r.description},
                          {"instances", r.instances}});
      }
      studies.push_back({{"uid", s.uid},
                         {"date", s.date},
                         {"description", s.description},
                         {"accession", s.accession},
                         {"instances", s.instances},
                         {"series", series}});
    }
    out.push_back(
        {{"id", p.id}, {"name", p.name}, {"birth_date", p.birth_date}, {"studies", studies}});
  }
  return {{"patients", out}};
}

}  // namespace idv::dicom::net
