idv_add_gtest(phantom_tests LABELS phantom
  SOURCES ThoraxPhantomTest.cpp BreastPhantomTest.cpp
  DEPS idv_phantoms idv_breast)
idv_add_gtest(phantom_dicom_tests LABELS phantom
  SOURCES DicomRoundTripTest.cpp
  DEPS idv_phantoms idv_dicom DCMTK::dcmseg DCMTK::dcmfg DCMTK::dcmiod DCMTK::dcmdata)
