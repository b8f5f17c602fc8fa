#include "idv/dicom/SeriesMetadata.h"

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcuid.h>

namespace idv::dicom {

std::string newUid() {
  char buf[100];
  dcmGenerateUniqueIdentifier(buf, SITE_INSTANCE_UID_ROOT);
  return buf;
}

void assignMissingUids(SeriesMetadata& m) {
  if (m.study_uid.empty()) {
    m.study_uid = newUid();
  }
  if (m.series_uid.empty()) {
    m.series_uid = newUid();
  }
  if (m.frame_of_reference_uid.empty()) {
    m.frame_of_reference_uid = newUid();
  }
}

}  // namespace idv::dicom
