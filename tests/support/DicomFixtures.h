// Test inputs built with DCMTK: small CT series with known voxels, edited or re-encoded file
// by file to produce the layouts and quirks PACS exports have.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dctk.h>

#include "idv/core/Volume.h"
#include "idv/dicom/SeriesMetadata.h"

namespace idv::test {

struct SyntheticSeries {
  CtVolume volume;  ///< the HU written
  dicom::WrittenSeries written;
};

/// A CT series whose voxel (i, j, k) holds (37 i + 11 j + 101 k) mod 3000 - 1000 HU.
SyntheticSeries writeRampSeries(const std::filesystem::path& dir, Size3 size = {16, 12, 8},
                                Vec3 spacing = {0.8, 0.7, 2.5}, Mat3 direction = identity3(),
                                dicom::SeriesMetadata meta = {});

/// Loads `file`, lets `edit` change its dataset and saves it again (same transfer syntax).
void editFile(const std::filesystem::path& file, const std::function<void(DcmDataset&)>& edit);

/// Re-encodes `file` in place into `xfer` (JPEG lossless, JPEG-LS, RLE, big endian, deflate).
void reencode(const std::filesystem::path& file, E_TransferSyntax xfer);

/// Writes a DICOMDIR in `dir` indexing the given files (paths relative to `dir`).
void writeDicomdir(const std::filesystem::path& dir, const std::vector<std::string>& relativeFiles);

/// Writes a directory file `file` (any name, e.g. DIRFILE) with DCMTK's DicomDirInterface,
/// indexing `relativeFiles`, named relative to `base` (its own folder or a file-set root).
void writeDirectoryFile(const std::filesystem::path& file, const std::filesystem::path& base,
                        const std::vector<std::string>& relativeFiles);

/// Writes a directory file `file` whose top-level records, of DICOMDIR record type `type`
/// ("STUDY", "SERIES", ...), each reference another directory file by the File ID given
/// ("ST1\\DIRFILE"), as some vendors' CD exports nest them. `sayClass` = false leaves out
/// ReferencedSOPClassUIDInFile, so a reader must look into the file to know what it is.
void writeDirectoryOfDirectories(const std::filesystem::path& file, const std::string& type,
                                 const std::vector<std::string>& fileIds, bool sayClass = true);

}  // namespace idv::test
