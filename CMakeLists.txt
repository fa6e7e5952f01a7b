cmake_minimum_required(VERSION 3.16)
project(laflector VERSION 0.1.0 LANGUAGES CXX)

# Release by default: MRPT's templates and our hot loops are ~10x slower at -O0.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Every app lands in build/bin/: outside tools script against that path.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)

option(LAFLECTOR_BUILD_TESTS "Build the GoogleTest suite" ON)
option(LAFLECTOR_BUILD_BENCH "Build the benchmarks" ON)
option(LAFLECTOR_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
# OFF (./laflector fuzz's build-fuzz/): no apps, and the libraries only as the fuzz targets need them.
option(LAFLECTOR_BUILD_APPS "Build the apps (build/bin/laflector-*)" ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# A binary records only the shared libraries it calls (Debian's linker
# records every one on the command line): each costs start-up time.
add_link_options(-Wl,--as-needed)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
# Install layout: apps in bin/, shipped data in share/laflector/ (common/data_path.h).
include(GNUInstallDirs)
set(LAFLECTOR_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/laflector)
include(LaflectorHelpers)
include(LaflectorDependencies)

# Where the shared real recordings live (tests skip cleanly when it is absent).
set(LAFLECTOR_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Real recordings")

enable_testing()
if(LAFLECTOR_BUILD_APPS)
  add_subdirectory(lcm_types)
  add_subdirectory(src)
  add_subdirectory(apps)
else()
  add_subdirectory(lcm_types EXCLUDE_FROM_ALL)
  add_subdirectory(src EXCLUDE_FROM_ALL)
endif()
if(LAFLECTOR_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(LAFLECTOR_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(LAFLECTOR_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

# Any executable may load liblaflector_mrpt.so at run time (src/mrpt_module):
# building one builds the module.
laflector_depend_on_mrpt_module(${PROJECT_SOURCE_DIR})

# cmake --install, systemd units, CPack (.deb).
include(LaflectorInstall)
