# dicom/net: the PACS node, its configuration and the retrieval's folder (unit, no network), and
# the round trips against a real PACS -- Orthanc on 127.0.0.1, started by the tests.
idv_add_gtest(pacs_unit_tests LABELS unit
  SOURCES PacsNodeTest.cpp
  DEPS idv_dicom_net idv_test_dicom_fixtures)
idv_add_gtest(pacs_orthanc_tests LABELS phantom
  SOURCES OrthancRoundTripTest.cpp
  DEPS idv_dicom_net idv_test_dicom_fixtures idv_dicom nlohmann_json::nlohmann_json)
