# build/bin/laflector-spy: lcm-spy with the project's type jar (lcm_types/ builds it).
# The installed launcher finds the jar beside its own folder (../share/laflector).
if(TARGET laflector_lcm_jar)
  set(TYPES_JAR ${PROJECT_BINARY_DIR}/share/laflector_lcm_types.jar)
  configure_file(laflector-spy.in ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/laflector-spy @ONLY
    FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
  file(RELATIVE_PATH bin_to_data /p/${CMAKE_INSTALL_BINDIR} /p/${LAFLECTOR_INSTALL_DATADIR})
  set(TYPES_JAR "$(dirname \"$(readlink -f \"$0\")\")/${bin_to_data}/laflector_lcm_types.jar")
  configure_file(laflector-spy.in ${CMAKE_CURRENT_BINARY_DIR}/installed/laflector-spy @ONLY)
  install(PROGRAMS ${CMAKE_CURRENT_BINARY_DIR}/installed/laflector-spy DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
