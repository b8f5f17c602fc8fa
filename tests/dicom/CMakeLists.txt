add_library(idv_test_dicom_fixtures STATIC ../support/DicomFixtures.cpp)
target_include_directories(idv_test_dicom_fixtures PUBLIC ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(idv_test_dicom_fixtures PUBLIC idv_test_support idv_dicom DCMTK::dcmdata DCMTK::dcmjpeg DCMTK::dcmjpls)
idv_target_defaults(idv_test_dicom_fixtures)

idv_add_gtest(dicom_sorting_tests LABELS unit SOURCES SliceSortingTest.cpp DEPS idv_dicom)
idv_add_gtest(dicom_import_tests LABELS unit
  SOURCES DicomImportTest.cpp MaskReaderTest.cpp BadInputTest.cpp MeasurementReportTest.cpp
  DEPS idv_test_dicom_fixtures)
add_library(idv_test_itk_reference STATIC ../support/ItkReference.cpp)
target_include_directories(idv_test_itk_reference PUBLIC ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(idv_test_itk_reference PUBLIC idv_core_itk)
idv_target_defaults(idv_test_itk_reference)

idv_add_gtest(dicom_shared_data_tests LABELS realdata
  SOURCES SharedDataTest.cpp RealExportTest.cpp
  DEPS idv_test_dicom_fixtures idv_test_itk_reference)
# NOT_SANITIZED: its reference is ITK's reader (a minute of instrumented ITK templates to
# build); our reader runs under the sanitizers in dicom_import_tests and phantom_dicom_tests.
idv_add_gtest(dicom_itk_crosscheck_tests LABELS phantom NOT_SANITIZED
  SOURCES ItkCrossCheckTest.cpp
  DEPS idv_test_dicom_fixtures idv_test_itk_reference idv_phantoms)
