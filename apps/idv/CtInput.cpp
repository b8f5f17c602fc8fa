#include "CtInput.h"

#include "idv/core/Errors.h"

namespace idv::cli {

void requireCtInHu(const dicom::LoadedSeries& series, const std::string& path) {
  if (series.modality != "CT" || series.isFloat()) {
    throw InputError(path + ": nodule detection needs a CT series in HU; series " +
                     series.series_uid + " is " +
                     (series.modality.empty() ? "of unknown modality" : series.modality));
  }
}

}  // namespace idv::cli
