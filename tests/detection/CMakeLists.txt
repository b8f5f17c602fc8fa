idv_add_gtest(detection_unit_tests LABELS unit
  SOURCES EigenAndBlobTest.cpp ScaleSpaceTest.cpp ModelAndFrocTest.cpp
  DEPS idv_detection)
idv_add_gtest(detection_phantom_tests LABELS phantom
  SOURCES LungMaskTest.cpp
  DEPS idv_detection idv_phantoms)
# FROC on four thorax phantoms of test seeds (about 80 s in a release build): slow.
idv_add_gtest(detection_froc_tests LABELS slow
  SOURCES FrocPhantomTest.cpp
  DEPS idv_detection idv_phantoms)
idv_add_gtest(detection_shared_data_tests LABELS realdata
  SOURCES SharedDataDetectionTest.cpp
  DEPS idv_detection idv_dicom)
