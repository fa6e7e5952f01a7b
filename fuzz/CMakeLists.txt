# libFuzzer targets (only with -DLAFLECTOR_BUILD_FUZZ=ON and clang): `./laflector fuzz [SECONDS]`
# (scripts/fuzz.sh) configures build-fuzz/ with only these, builds them and runs each on its corpus.
# Every fuzz_<name>.cpp here is a target with its seeds in corpus/<name>/ (docs/fuzzing.md).
# The parsers are compiled here again with coverage and ASan/UBSan, so the
# rest of the build stays uninstrumented.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "LAFLECTOR_BUILD_FUZZ needs clang (CXX=clang++)")
endif()

set(fuzz_flags -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -g -O1)
set(s ${PROJECT_SOURCE_DIR}/src/sensors)
add_library(laflector_fuzz_parsers STATIC
  ${s}/scan.cpp ${s}/lcm_scan_codec.cpp ${s}/byte_io.cpp ${s}/scan_hygiene.cpp ${s}/ros_laser_scan.cpp
  ${s}/zip_reader.cpp ${s}/ros1_bag.cpp ${s}/ros1_bag_source.cpp ${s}/lcm_log_source.cpp)
target_include_directories(laflector_fuzz_parsers PUBLIC ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(laflector_fuzz_parsers PUBLIC ${fuzz_flags})
target_link_options(laflector_fuzz_parsers PUBLIC -fsanitize=address,undefined)
target_link_libraries(laflector_fuzz_parsers PUBLIC
  laflector::common laflector::site laflector::lcm_types Eigen3::Eigen BZip2::BZip2 laflector_lz4 ZLIB::ZLIB)

file(GLOB fuzz_sources RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(f ${fuzz_sources})
  string(REGEX REPLACE "^fuzz_(.*)\\.cpp$" "\\1" t ${f})
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE laflector_fuzz_parsers)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
endforeach()

add_executable(make_seed_corpus EXCLUDE_FROM_ALL make_seed_corpus.cpp)  # `cmake --build build-fuzz --target make_seed_corpus`
target_sources(make_seed_corpus PRIVATE ${PROJECT_SOURCE_DIR}/src/sensors/ros1_bag_writer.cpp)
target_link_libraries(make_seed_corpus PRIVATE laflector_fuzz_parsers)
