// An independent reader for cross-checks: ITK's GDCM series reader (not used by idv itself).
#pragma once

#include <filesystem>
#include <string>

#include "idv/core/Volume.h"

namespace idv::test {

/// Reads the series in `dir` (first series GDCM finds) as int16 with ITK + GDCM.
CtVolume readWithItkGdcm(const std::filesystem::path& dir, double* paddingStoredValue = nullptr);

}  // namespace idv::test
