// Registers DCMTK's JPEG, JPEG-LS and RLE decoders once per process.
#pragma once

namespace idv::dicom::detail {
void registerCodecs();
}
