# MRPT's maps, observations and ICP and OpenCV's image codecs behind one
# module loaded on first use (api.h says why): liblaflector_mrpt.so.

# The module itself: the only target that links them.
add_library(laflector_mrpt MODULE module.cpp rawlog_impl.cpp)
target_include_directories(laflector_mrpt PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(laflector_mrpt PRIVATE laflector::sensors laflector::common
  mrpt::obs mrpt::maps mrpt::slam opencv_core opencv_imgcodecs)
target_compile_options(laflector_mrpt PRIVATE ${LAFLECTOR_WARNINGS})
# Only laflector_mrpt_module_api is exported: the copies of our static
# libraries inside stay private to it.
set_target_properties(laflector_mrpt PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_options(laflector_mrpt PRIVATE -Wl,--exclude-libs,ALL -Wl,--no-undefined)
install(TARGETS laflector_mrpt LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/laflector)

# The apps' side: finds and loads the module (no MRPT, no codecs).
laflector_add_library(mrpt_client SOURCES client.cpp DEPS laflector::common opencv_core Eigen3::Eigen ${CMAKE_DL_LIBS})
file(RELATIVE_PATH laflector_bin_to_module /p/${CMAKE_INSTALL_BINDIR} /p/${CMAKE_INSTALL_LIBDIR}/laflector)
set_source_files_properties(client.cpp PROPERTIES COMPILE_DEFINITIONS
  "LAFLECTOR_MODULE_BUILD_PATH=\"$<TARGET_FILE:laflector_mrpt>\";LAFLECTOR_BIN_TO_MODULE=\"${laflector_bin_to_module}/$<TARGET_FILE_NAME:laflector_mrpt>\"")
