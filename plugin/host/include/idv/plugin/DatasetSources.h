// Where the workstation's datasets come from: a loaded DICOM series (CT in HU, MR in scanner
// units, DCE phases), or the built-in demo phantoms (thorax CT with nodules, breast DCE-MRI with
// its tumour mask). Titles carry modality, description and size, never the patient's name or ID.
#pragma once

#include <filesystem>
#include <memory>

#include "idv/dicom/Scanner.h"
#include "idv/dicom/SeriesLoader.h"
#include "idv/phantoms/ThoraxPhantom.h"
#include "idv/plugin/Dataset.h"

namespace idv::plugin {

/// Takes the series' volumes. Float data (rare: values that do not fit int16) is rounded and
/// clamped to int16 with a warning. Throws InputError for a modality other than CT or MR.
std::shared_ptr<Dataset> datasetFromSeries(dicom::LoadedSeries series);

/// The first DICOM SEG or RTSTRUCT of `scan` that references one of `series_uids` and fits the
/// dataset's grid becomes its mask (a tumour delivered with the study); masks that reference
/// another series are skipped, and unreadable ones leave a warning naming the file. Returns
/// whether a mask was attached.
bool attachMask(Dataset& dataset, const dicom::ScanResult& scan,
                const std::vector<std::string>& series_uids);

/// The demo thorax CT's phantom (256 x 256 x 80, 1.4 x 1.4 x 4 mm, noise and partial-volume
/// blur); its truth lists the nodules the demo holds.
phantoms::ThoraxSpec thoraxDemoSpec(std::uint64_t seed = 1);
/// The demo thorax CT, made from thoraxDemoSpec(seed).
std::shared_ptr<Dataset> thoraxDemo(std::uint64_t seed = 1);
/// The demo breast DCE-MRI (6 phases, two tumours as the mask).
std::shared_ptr<Dataset> breastDemo(std::uint64_t seed = 1);

}  // namespace idv::plugin
