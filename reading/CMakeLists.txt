# reading: a reader's decisions on the findings of one series (accept / reject / uncertain,
# notes, edited axes, nodules the reader added), their reading file, the findings a report
# carries, and the Lung-RADS suggestion. No Qt, no DCMTK: the Findings dock and `idv report`
# both drive it.
idv_add_module(reading
  SOURCES src/Reading.cpp src/ReadingJson.cpp src/LungRads.cpp
  PUBLIC_DEPS idv_core nlohmann_json::nlohmann_json)
