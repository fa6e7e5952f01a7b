# Install rules for the shipped data, the systemd units, and CPack (.deb).
# Apps install themselves (laflector_add_app). Layout: common/data_path.h.
#   cmake --install build --prefix PREFIX     -> PREFIX/bin, PREFIX/share/laflector
#   (cd build && cpack -G DEB)                -> build/laflector_<version>_<arch>.deb

# Shipped data: driver .ini files, models, default options, built-in worlds.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/maps/ DESTINATION ${LAFLECTOR_INSTALL_DATADIR}
  PATTERN "*.pyc" EXCLUDE)
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/train_cnn.py DESTINATION ${LAFLECTOR_INSTALL_DATADIR}/scripts)
if(TARGET laflector_lcm_jar)
  install(FILES ${PROJECT_BINARY_DIR}/share/laflector_lcm_types.jar DESTINATION ${LAFLECTOR_INSTALL_DATADIR})
endif()
# The dashboard's page (plain HTML/CSS/JS, laflector-web serves it).
if(IS_DIRECTORY ${PROJECT_SOURCE_DIR}/web)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/web/ DESTINATION ${LAFLECTOR_INSTALL_DATADIR}/web)
endif()
install(FILES ${PROJECT_SOURCE_DIR}/docs/service.md DESTINATION ${CMAKE_INSTALL_DOCDIR} OPTIONAL)

# systemd units, written at install time so that ExecStart names the bin/ of
# the prefix actually installed to (cmake --install --prefix, or /usr in the .deb).
set(LAFLECTOR_UNITS laflector-node@.service laflector-tracker.service laflector-report.service
    laflector-web.service laflector.target)
install(FILES ${PROJECT_SOURCE_DIR}/packaging/systemd/laflector.env
  DESTINATION ${LAFLECTOR_INSTALL_DATADIR}/systemd)
install(CODE "
  set(units_dir \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/lib/systemd/system\")
  set(LAFLECTOR_BIN \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}\")
  file(MAKE_DIRECTORY \"\${units_dir}\")
  foreach(u ${LAFLECTOR_UNITS})
    configure_file(\"${PROJECT_SOURCE_DIR}/packaging/systemd/\${u}\" \"\${units_dir}/\${u}\" @ONLY)
    message(STATUS \"Installing: \${units_dir}/\${u}\")
  endforeach()
")

# CPack: one .deb with the Debian dependencies declared. The shared libraries
# the apps link come from dpkg-shlibdeps; what they run or read at run time is
# listed by hand.
set(CPACK_PACKAGE_NAME laflector)
set(CPACK_PACKAGE_VENDOR "LaFlector")
set(CPACK_PACKAGE_CONTACT "LaFlector maintainers <laflector@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Fused multi-LiDAR people tracking service (nodes, tracker, analytics, dashboard)")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "fonts-dejavu-core")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "liblcm-bin, liblcm-java, default-jre-headless | java-runtime-headless, libjchart2d-java")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "mosquitto, mosquitto-clients, influxdb")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${PROJECT_SOURCE_DIR}/packaging/debian/postinst ${PROJECT_SOURCE_DIR}/packaging/debian/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_GENERATOR DEB)
include(CPack)
