# dicom: everything DICOM, through DCMTK only (reading, sorting, decoding, writing, SEG).
idv_add_module(dicom
  SOURCES
    src/Codecs.cpp
    src/DcmtkSupport.cpp
    src/DicomdirReader.cpp
    src/ImageHeader.cpp
    src/PixelDecoder.cpp
    src/ScanReport.cpp
    src/Scanner.cpp
    src/SeriesLoader.cpp
    src/SliceSorting.cpp
    src/MaskReader.cpp
    src/SegWriter.cpp
    src/MeasurementReport.cpp
    src/SeriesMetadata.cpp
    src/SeriesWriter.cpp
  PUBLIC_DEPS idv_core nlohmann_json::nlohmann_json
  PRIVATE_DEPS TBB::tbb DCMTK::dcmdata DCMTK::dcmimgle DCMTK::dcmjpeg DCMTK::dcmjpls DCMTK::dcmseg
               DCMTK::dcmfg DCMTK::dcmiod DCMTK::dcmrt DCMTK::dcmsr DCMTK::cmr)
add_subdirectory(net)
