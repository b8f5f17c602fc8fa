# report: what a reading hands to PACS and to the referring physician -- the DICOM SR
# (TID 1500) and SEG of the reported nodules and a human-readable HTML report with key images
# and the suggested Lung-RADS category. Driven by `idv report` and the workstation's
# File > Export report alike.
idv_add_module(report
  SOURCES src/KeyImages.cpp src/HtmlReport.cpp src/ReportExport.cpp
  PUBLIC_DEPS idv_reading idv_dicom
  PRIVATE_DEPS idv_detection idv_importance idv_views_logic)
