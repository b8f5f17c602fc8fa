idv_add_gtest(reading_unit_tests LABELS unit
  SOURCES ReadingTest.cpp LungRadsTest.cpp
  DEPS idv_reading)
