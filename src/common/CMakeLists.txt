laflector_add_library(common
  SOURCES skip_counter.cpp strict_yaml.cpp progress.cpp csv.cpp data_path.cpp listen_address.cpp
  DEPS yaml-cpp::yaml-cpp Threads::Threads)
# dataPath(): the source and build trees (for apps run from the build tree) and
# the install's bin -> share/laflector relative path (for installed apps).
# On this one file only, so that a moved checkout recompiles one object.
file(RELATIVE_PATH laflector_bin_to_data /p/${CMAKE_INSTALL_BINDIR} /p/${LAFLECTOR_INSTALL_DATADIR})
set_source_files_properties(data_path.cpp PROPERTIES COMPILE_DEFINITIONS
  "LAFLECTOR_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\";LAFLECTOR_BUILD_DIR=\"${PROJECT_BINARY_DIR}\";LAFLECTOR_BIN_TO_DATA=\"${laflector_bin_to_data}\"")
