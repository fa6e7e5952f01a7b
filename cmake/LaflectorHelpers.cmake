# Small helpers so module CMakeLists stay a few lines long.

# yaml-cpp 0.7's config exports the plain library name; give it a target name.
macro(yaml_cpp_target_fixup)
  if(NOT TARGET yaml-cpp::yaml-cpp)
    if(TARGET yaml-cpp)
      add_library(yaml-cpp::yaml-cpp ALIAS yaml-cpp)
    else()
      add_library(yaml-cpp::yaml-cpp INTERFACE IMPORTED)
      set_target_properties(yaml-cpp::yaml-cpp PROPERTIES
        INTERFACE_LINK_LIBRARIES "${YAML_CPP_LIBRARIES}"
        INTERFACE_INCLUDE_DIRECTORIES "${YAML_CPP_INCLUDE_DIR}")
    endif()
  endif()
endmacro()

# -Wno-maybe-uninitialized: lcm-gen decode() trips it once inlined (false positive).
set(LAFLECTOR_WARNINGS -Wall -Wextra -Wpedantic $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)

# laflector_add_library(<name> SOURCES ... [DEPS ...])
# Builds laflector_<name> (alias laflector::<name>); headers are included as
# "<module>/<file>.h" from src/.
function(laflector_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(laflector_${name} ${ARG_SOURCES})
  add_library(laflector::${name} ALIAS laflector_${name})
  target_include_directories(laflector_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(laflector_${name} PUBLIC ${ARG_DEPS})
  target_compile_options(laflector_${name} PRIVATE ${LAFLECTOR_WARNINGS})
endfunction()

# laflector_add_app(<name> SOURCES ... [DEPS ...]) -> build/bin/laflector-<name>, installed to bin/
function(laflector_add_app name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(laflector-${name} ${ARG_SOURCES})
  target_link_libraries(laflector-${name} PRIVATE ${ARG_DEPS})
  target_compile_options(laflector-${name} PRIVATE ${LAFLECTOR_WARNINGS})
  # Every app is installed; its data it finds through common/data_path.h.
  install(TARGETS laflector-${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

# laflector_add_test(<name> SOURCES ... [DEPS ...] [LABELS ...] [TIMEOUT s])
# A GoogleTest binary whose cases ctest discovers one by one. Tests see:
#   LAFLECTOR_SOURCE_DIR, LAFLECTOR_BINARY_DIR (apps in bin/), LAFLECTOR_DATA_DIR.
# Every case requires the fixture `shared_untouched` (tests/shared_guard): ../shared must not change.
function(laflector_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} laflector::testing GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${LAFLECTOR_WARNINGS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  gtest_discover_tests(${name}
    DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT ${ARG_TIMEOUT} FIXTURES_REQUIRED shared_untouched LABELS "${ARG_LABELS}")
endfunction()

# Adds every immediate subfolder of the current folder that has a CMakeLists.txt,
# in sorted order, so a new module needs no edit here.
function(laflector_add_subdirectories)
  file(GLOB children RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
  list(SORT children)
  foreach(child ${children})
    if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${child}
       AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
      add_subdirectory(${child})
    endif()
  endforeach()
endfunction()

# Makes every executable under `dir` (recursively) depend on the MRPT module
# (src/mrpt_module), which apps load at run time and so do not link. The
# fuzz targets (fuzz/) read no rawlog and are left alone.
function(laflector_depend_on_mrpt_module dir)
  if(NOT TARGET laflector_mrpt OR dir STREQUAL "${PROJECT_SOURCE_DIR}/fuzz")
    return()
  endif()
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t ${targets})
    get_target_property(type ${t} TYPE)
    if(type STREQUAL "EXECUTABLE")
      add_dependencies(${t} laflector_mrpt)
    endif()
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(d ${subdirs})
    laflector_depend_on_mrpt_module(${d})
  endforeach()
endfunction()
