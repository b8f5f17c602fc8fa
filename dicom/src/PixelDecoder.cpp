#include "PixelDecoder.h"

#include <cmath>

#include "Codecs.h"
#include "DcmtkSupport.h"
#include "idv/core/Errors.h"

namespace idv::dicom::detail {

void requireVolumeImage(const ImageHeader& h) {
  const std::string f = h.file.string();
  if (h.samples_per_pixel != 1 ||
      (h.photometric != "MONOCHROME1" && h.photometric != "MONOCHROME2")) {
    throw InputError(
        f + ": photometric interpretation " + h.photometric + " with " +
        std::to_string(h.samples_per_pixel) +
        " samples per pixel is a colour image; only monochrome images load as volumes");
  }
  if (!h.float_pixels && h.bits_allocated != 8 && h.bits_allocated != 16 &&
      h.bits_allocated != 32) {
    throw InputError(f + ": BitsAllocated " + std::to_string(h.bits_allocated) +
                     " is not supported (8, 16, 32)");
  }
  if (!h.float_pixels && (h.bits_stored == 0 || h.bits_stored > h.bits_allocated ||
                          h.high_bit >= h.bits_allocated || h.high_bit + 1 < h.bits_stored)) {
    throw InputError(f + ": BitsStored " + std::to_string(h.bits_stored) + " / HighBit " +
                     std::to_string(h.high_bit) + " do not fit BitsAllocated " +
                     std::to_string(h.bits_allocated));
  }
  if (h.rows == 0 || h.columns == 0) {
    throw InputError(f + ": Rows or Columns is zero");
  }
}

DecodedFrames decodeFrames(const ImageHeader& h, float paddingValue) {
  requireVolumeImage(h);
  registerCodecs();
  const std::string f = h.file.string();
  DcmFileFormat ff;
  OFCondition c = ff.loadFile(h.file.c_str());
  if (c.bad()) {
    throw InputError(f + ": cannot read: " + c.text());
  }
  DcmDataset& ds = *ff.getDataset();
  DecodedFrames out;
  out.frame_pixels = static_cast<std::size_t>(h.rows) * h.columns;
  const std::size_t n = out.frame_pixels * h.frames;
  out.values.resize(n);
  auto slopeOf = [&](std::size_t frame) {
    return h.frame_headers[std::min(frame, h.frame_headers.size() - 1)];
  };

  if (h.float_pixels) {
    const Float32* fp = nullptr;
    const Float64* dp = nullptr;
    unsigned long count = 0;
    if (ds.findAndGetFloat32Array(DCM_FloatPixelData, fp, &count).good() && fp != nullptr) {
      if (count < n) {
        throw InputError(f + ": FloatPixelData holds " + std::to_string(count) + " values, " +
                         std::to_string(n) + " needed");
      }
      for (std::size_t i = 0; i < n; ++i) {
        out.values[i] = fp[i];
      }
    } else if (ds.findAndGetFloat64Array(DCM_DoubleFloatPixelData, dp, &count).good() &&
               dp != nullptr) {
      if (count < n) {
        throw InputError(f + ": DoubleFloatPixelData holds " + std::to_string(count) + " values, " +
                         std::to_string(n) + " needed");
      }
      for (std::size_t i = 0; i < n; ++i) {
        out.values[i] = static_cast<float>(dp[i]);
      }
    } else {
      throw InputError(f + ": float pixel data is missing or unreadable");
    }
    return out;
  }

  if (!ds.tagExists(DCM_PixelData)) {
    throw InputError(f + ": no PixelData");
  }
  // Native syntaxes (implicit/explicit, big endian, deflate) are decoded on read; only
  // encapsulated ones need a codec.
  if (DcmXfer(ds.getOriginalXfer()).isEncapsulated() &&
      (ds.chooseRepresentation(EXS_LittleEndianExplicit, nullptr).bad() ||
       !ds.canWriteXfer(EXS_LittleEndianExplicit))) {
    throw InputError(f + ": cannot decode pixel data in transfer syntax " + h.transfer_syntax_name +
                     " (" + h.transfer_syntax_uid + "): DCMTK 3.6.7 has no decoder for it");
  }
  const unsigned lowBit = h.high_bit + 1u - h.bits_stored;
  const std::uint64_t mask =
      (h.bits_stored >= 32) ? 0xffffffffull : ((1ull << h.bits_stored) - 1ull);
  const bool isSigned = h.pixel_representation == 1;
  auto stored = [&](std::uint64_t raw) -> double {
    const std::uint64_t v = (raw >> lowBit) & mask;
    if (isSigned && h.bits_stored < 64 && ((v >> (h.bits_stored - 1)) & 1ull)) {
      return static_cast<double>(static_cast<std::int64_t>(v) -
                                 static_cast<std::int64_t>(1ull << h.bits_stored));
    }
    return static_cast<double>(v);
  };
  auto convert = [&](const auto* px, unsigned long count) {
    if (px == nullptr || count < n) {
      throw InputError(f + ": PixelData holds " + std::to_string(px == nullptr ? 0 : count) +
                       " values, Rows x Columns x Frames needs " + std::to_string(n));
    }
    for (std::size_t fr = 0; fr < h.frames; ++fr) {
      const FrameHeader& fh = slopeOf(fr);
      for (std::size_t p = 0; p < out.frame_pixels; ++p) {
        const std::size_t i = fr * out.frame_pixels + p;
        const double s = stored(static_cast<std::uint64_t>(px[i]));
        if (h.pixel_padding && s == *h.pixel_padding) {
          out.values[i] = paddingValue;
          ++out.padded_pixels;
        } else {
          out.values[i] = static_cast<float>(s * fh.slope + fh.intercept);
        }
      }
    }
  };
  unsigned long count = 0;
  if (h.bits_allocated == 8) {
    const Uint8* px = nullptr;
    ds.findAndGetUint8Array(DCM_PixelData, px, &count);
    convert(px, count);
  } else if (h.bits_allocated == 16) {
    const Uint16* px = nullptr;
    ds.findAndGetUint16Array(DCM_PixelData, px, &count);
    convert(px, count);
  } else {
    const Uint32* px = nullptr;
    DcmElement* e = nullptr;
    if (ds.findAndGetElement(DCM_PixelData, e).good()) {
      Uint8* bytes = nullptr;
      e->getUint8Array(bytes);
      px = reinterpret_cast<const Uint32*>(bytes);
      count = e->getLength() / 4;
    }
    convert(px, count);
  }
  return out;
}

}  // namespace idv::dicom::detail
