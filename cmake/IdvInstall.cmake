# Install layout and the Debian package. The programs find their plugins in ../lib/idv/plugins
# and their resources in ../share/idv relative to their own folder (PluginRegistry,
# idv::resourceDir), so the layout below is fixed whatever CMAKE_INSTALL_PREFIX is:
#   bin/                idv, idv-workstation, idv-fit-nodule-model, idv-plot
#   lib/idv/plugins/    the workstation's plugin modules
#   share/idv/          transfer functions, scenes, the nodule model
#   share/applications, share/icons/hicolor/scalable/apps: the desktop entry and its icon
install(TARGETS idv idv-workstation idv-fit-nodule-model RUNTIME DESTINATION bin)
if(TARGET idv-plot)
  install(TARGETS idv-plot RUNTIME DESTINATION bin)
endif()
install(TARGETS idv-importance idv-slices LIBRARY DESTINATION lib/idv/plugins)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/resources/ DESTINATION share/idv)
install(FILES ${PROJECT_SOURCE_DIR}/packaging/idv-workstation.desktop
  DESTINATION share/applications)
install(FILES ${PROJECT_SOURCE_DIR}/packaging/idv.svg DESTINATION share/icons/hicolor/scalable/apps)

# cpack -G DEB (from the build folder): idv_<version>_<arch>.deb for Debian 12. Its runtime
# dependencies (Qt 6, VTK 9.1, ITK 5.2, DCMTK 3.6.7, oneTBB, ...) are read off the installed
# binaries by dpkg-shlibdeps, so they are the libraries the programs really load.
set(CPACK_GENERATOR "DEB")
set(CPACK_PACKAGE_NAME "idv")
set(CPACK_PACKAGE_VENDOR "idv developers")
set(CPACK_PACKAGE_CONTACT "idv developers <idv@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Importance-driven diagnostic workstation for lung CT and breast DCE-MRI")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX "/usr")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION "science")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# Loaded at run time, so invisible to dpkg-shlibdeps: the Qt platform plugins (xcb, offscreen).
set(CPACK_DEBIAN_PACKAGE_DEPENDS "qt6-qpa-plugins")
set(CPACK_STRIP_FILES ON)
include(CPack)
