# Test helpers (not installed; only tests link it).
laflector_add_library(testing SOURCES test_util.cpp process.cpp)
target_compile_definitions(laflector_testing PRIVATE
  LAFLECTOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LAFLECTOR_BINARY_DIR="${PROJECT_BINARY_DIR}"
  LAFLECTOR_DEFAULT_DATA_DIR="${LAFLECTOR_DATA_DIR}")
