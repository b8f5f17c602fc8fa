#include "DicomFixtures.h"

#include <stdexcept>

#include <dcmtk/dcmdata/dcddirif.h>
#include <dcmtk/dcmdata/dcdicdir.h>
#include <dcmtk/dcmdata/dcrleerg.h>
#include <dcmtk/dcmjpeg/djencode.h>
#include <dcmtk/dcmjpeg/djrplol.h>
#include <dcmtk/dcmjpls/djencode.h>
#include <dcmtk/dcmjpls/djrparam.h>

#include "idv/dicom/SeriesWriter.h"

namespace idv::test {

namespace fs = std::filesystem;

SyntheticSeries writeRampSeries(const fs::path& dir, Size3 size, Vec3 spacing, Mat3 direction,
                                dicom::SeriesMetadata meta) {
  SyntheticSeries s;
  s.volume = CtVolume(Geometry(size, spacing, {-20.0, 15.5, -100.25}, direction));
  for (std::int64_t k = 0; k < size.z; ++k) {
    for (std::int64_t j = 0; j < size.y; ++j) {
      for (std::int64_t i = 0; i < size.x; ++i) {
        s.volume.at(i, j, k) = static_cast<std::int16_t>((37 * i + 11 * j + 101 * k) % 3000 - 1000);
      }
    }
  }
  s.written = dicom::writeCtSeries(s.volume, std::move(meta), dir);
  return s;
}

void editFile(const fs::path& file, const std::function<void(DcmDataset&)>& edit) {
  DcmFileFormat ff;
  if (ff.loadFile(file.c_str()).bad()) {
    throw std::runtime_error("cannot load " + file.string());
  }
  // Large elements (PixelData) are read lazily from the file: read them now, before the file
  // is overwritten.
  ff.loadAllDataIntoMemory();
  edit(*ff.getDataset());
  const E_TransferSyntax xfer = ff.getDataset()->getOriginalXfer();
  if (ff.saveFile(file.c_str(), xfer).bad()) {
    throw std::runtime_error("cannot save " + file.string());
  }
}

void reencode(const fs::path& file, E_TransferSyntax xfer) {
  static const bool registered = [] {
    DJEncoderRegistration::registerCodecs();
    DJLSEncoderRegistration::registerCodecs();
    DcmRLEEncoderRegistration::registerCodecs();
    return true;
  }();
  (void)registered;
  DcmFileFormat ff;
  if (ff.loadFile(file.c_str()).bad()) {
    throw std::runtime_error("cannot load " + file.string());
  }
  DcmDataset* ds = ff.getDataset();
  const DcmXfer x(xfer);
  if (x.isEncapsulated()) {
    if (ds->chooseRepresentation(xfer, nullptr).bad() || !ds->canWriteXfer(xfer)) {
      throw std::runtime_error("cannot encode " + file.string() + " as " + x.getXferName());
    }
  }
  if (ff.saveFile(file.c_str(), xfer).bad()) {
    throw std::runtime_error("cannot save " + file.string() + " as " + x.getXferName());
  }
}

void writeDicomdir(const fs::path& dir, const std::vector<std::string>& relativeFiles) {
  writeDirectoryFile(dir / "DICOMDIR", dir, relativeFiles);
}

void writeDirectoryOfDirectories(const fs::path& file, const std::string& type,
                                 const std::vector<std::string>& fileIds, bool sayClass) {
  fs::remove(file);
  DcmDicomDir dir(file.c_str(), "IDVTEST");
  for (const std::string& id : fileIds) {
    // DCMTK refuses records that break the PATIENT/STUDY/SERIES hierarchy (as these exports
    // do), so the record is made as a private one and its type written afterwards.
    auto* rec = new DcmDirectoryRecord(ERT_Private, nullptr, OFFilename());
    if (dir.getRootRecord().insertSub(rec).bad()) {
      delete rec;
      throw std::runtime_error("cannot add a record to " + file.string());
    }
    rec->putAndInsertString(DCM_DirectoryRecordType, type.c_str());
    rec->findAndDeleteElement(DCM_PrivateRecordUID);
    rec->putAndInsertString(DCM_ReferencedFileID, id.c_str());
    if (sayClass) {
      rec->putAndInsertString(DCM_ReferencedSOPClassUIDInFile, UID_MediaStorageDirectoryStorage);
    }
  }
  if (dir.write().bad()) {
    throw std::runtime_error("cannot write " + file.string());
  }
}

void writeDirectoryFile(const fs::path& file, const fs::path& base,
                        const std::vector<std::string>& relativeFiles) {
  DicomDirInterface dd;
  // Real scans lack some attributes the General Purpose profile wants in its records (as
  // dcmmkdir +I does, they are invented).
  dd.enableInventMode(OFTrue);
  dd.enableInventPatientIDMode(OFTrue);
  const std::string dicomdir = file.string();
  if (dd.createNewDicomDir(DicomDirInterface::AP_GeneralPurpose, dicomdir.c_str(), "IDVTEST")
          .bad()) {
    throw std::runtime_error("cannot create " + dicomdir);
  }
  for (const std::string& f : relativeFiles) {
    const OFCondition c = dd.addDicomFile(f.c_str(), base.c_str());
    if (c.bad()) {
      throw std::runtime_error("cannot add " + f + " to DICOMDIR: " + c.text());
    }
  }
  if (dd.writeDicomDir().bad()) {
    throw std::runtime_error("cannot write " + dicomdir);
  }
}

}  // namespace idv::test
