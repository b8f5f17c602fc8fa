// Private: decodes the frames of one image file into modality values (float), through DCMTK.
#pragma once

#include <cstdint>
#include <vector>

#include "idv/dicom/ImageHeader.h"

namespace idv::dicom::detail {

struct DecodedFrames {
  std::vector<float> values;  ///< frames x rows x columns, x fastest
  std::size_t frame_pixels = 0;
  std::size_t padded_pixels = 0;
};

/// Checks what a volume needs (one sample, monochrome, 8/16/32 bits or float data) and
/// throws InputError naming the file and the problem otherwise.
void requireVolumeImage(const ImageHeader& h);

/// Decodes every frame: stored values (BitsStored, sign) x slope + intercept per frame;
/// PixelPaddingValue pixels become `padding_value`. Throws InputError naming the file and the
/// transfer syntax when DCMTK cannot decode it, or when PixelData is too short.
DecodedFrames decodeFrames(const ImageHeader& h, float padding_value);

}  // namespace idv::dicom::detail
