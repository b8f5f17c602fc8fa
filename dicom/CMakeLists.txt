# dicom: everything DICOM, through DCMTK only (reading, sorting, decoding, writing, SEG).
idv_add_module(dicom
  SOURCES
    src/Codecs.cpp
    src/DcmtkSupport.cpp
    src/SegWriter.cpp
    src/SeriesMetadata.cpp
    src/SeriesWriter.cpp
    src/SliceStackReader.cpp
  PUBLIC_DEPS idv_core
  PRIVATE_DEPS DCMTK::dcmdata DCMTK::dcmimgle DCMTK::dcmjpeg DCMTK::dcmjpls DCMTK::dcmseg
               DCMTK::dcmfg DCMTK::dcmiod DCMTK::dcmrt)
