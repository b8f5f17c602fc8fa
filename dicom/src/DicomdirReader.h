// The files a DICOMDIR names, as CD and PACS exports write them. Records with a
// ReferencedFileID name a file; a file of the Media Storage Directory SOP class (by the
// record's ReferencedSOPClassUIDInFile, or by the file's own meta header when the record does
// not say) is itself a directory file whose records are followed, to any depth. Its File IDs
// are taken relative to its own folder, else to the root DICOMDIR's folder. A directory file
// reached twice (a cycle) is not read again, with a warning; so is a missing file. File IDs
// matching only in letter case (a CD copied to a case-sensitive disk) are found.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace idv::dicom::detail {

struct DicomdirListing {
  std::vector<std::filesystem::path> files;            ///< image and other files, in record order
  std::vector<std::filesystem::path> directory_files;  ///< the root and every nested one read
  std::vector<std::string> warnings;                   ///< each names the directory file
};

/// Throws InputError naming `dicomdir` when the root cannot be parsed; a nested directory file
/// that cannot be parsed is skipped with a warning.
DicomdirListing listDicomdir(const std::filesystem::path& dicomdir);

}  // namespace idv::dicom::detail
