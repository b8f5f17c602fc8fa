#include "DicomFixtures.h"

#include <stdexcept>

#include <dcmtk/dcmdata/dcddirif.h>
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
  DicomDirInterface dd;
  const std::string dicomdir = (dir / "DICOMDIR").string();
  if (dd.createNewDicomDir(DicomDirInterface::AP_GeneralPurpose, dicomdir.c_str(), "IDVTEST")
          .bad()) {
    throw std::runtime_error("cannot create " + dicomdir);
  }
  for (const std::string& f : relativeFiles) {
    const OFCondition c = dd.addDicomFile(f.c_str(), dir.c_str());
    if (c.bad()) {
      throw std::runtime_error("cannot add " + f + " to DICOMDIR: " + c.text());
    }
  }
  if (dd.writeDicomDir().bad()) {
    throw std::runtime_error("cannot write " + dicomdir);
  }
}

}  // namespace idv::test
