idv_add_gtest(detection_unit_tests LABELS unit
  SOURCES EigenAndBlobTest.cpp ScaleSpaceTest.cpp ModelAndFrocTest.cpp ScanSuitabilityTest.cpp
    BallMorphologyTest.cpp CandidateFeaturesTest.cpp CandidateOverlapTest.cpp
    NoduleSegmentationTest.cpp
  DEPS idv_detection idv_core_itk)
idv_add_gtest(detection_phantom_tests LABELS phantom
  SOURCES LungMaskTest.cpp WorkingGridTest.cpp
  DEPS idv_detection idv_phantoms)
# FROC on four thorax phantoms of test seeds (about 80 s in a release build): slow.
idv_add_gtest(detection_froc_tests LABELS slow
  SOURCES FrocPhantomTest.cpp
  DEPS idv_detection idv_phantoms)
# Measurements on a 512-slice chest (about 11 s and 1.4 GB in a release build): slow.
idv_add_gtest(detection_thin_slice_tests LABELS slow
  SOURCES ThinSliceMeasurementTest.cpp
  DEPS idv_detection idv_phantoms)
idv_add_gtest(detection_shared_data_tests LABELS realdata
  SOURCES SharedDataDetectionTest.cpp
  DEPS idv_detection idv_dicom)

# The LIDC readers' outlines, read with Qt's XML stream reader, for the real-CT measurement tests.
add_library(idv_test_lidc STATIC ../support/LidcReadings.cpp)
target_include_directories(idv_test_lidc PUBLIC ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(idv_test_lidc PUBLIC idv_core Qt6::Core)
idv_target_defaults(idv_test_lidc)
idv_add_gtest(detection_measurement_tests LABELS realdata
  SOURCES NoduleMeasurementTest.cpp
  DEPS idv_detection idv_dicom idv_test_lidc)
idv_add_gtest(detection_measurement_phantom_tests LABELS phantom
  SOURCES NoduleMeasurementPhantomTest.cpp
  DEPS idv_detection idv_phantoms)
