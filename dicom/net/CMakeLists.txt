# dicom/net: the only network code in idv -- C-ECHO, C-FIND, C-GET, C-MOVE (with a storage SCP
# that listens only during the move) and C-STORE through DCMTK's dcmnet, TLS through dcmtls.
# Linked by the `idv pacs` commands and the workstation's PACS dialog, never by a plugin.
idv_add_module(dicom_net
  SOURCES
    src/Association.cpp
    src/MoveDestination.cpp
    src/PacsNode.cpp
    src/PacsQuery.cpp
    src/PacsRetrieve.cpp
    src/PacsStore.cpp
    src/RetrievalFolder.cpp
  PUBLIC_DEPS idv_core nlohmann_json::nlohmann_json
  PRIVATE_DEPS DCMTK::dcmnet DCMTK::dcmtls DCMTK::dcmdata)
