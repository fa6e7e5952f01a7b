# Test helpers (not installed; only tests and benchmarks link it).
laflector_add_library(testing SOURCES test_util.cpp process.cpp web_client.cpp chromium.cpp
  DEPS Boost::headers Threads::Threads nlohmann_json::nlohmann_json)
target_compile_definitions(laflector_testing PRIVATE
  LAFLECTOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LAFLECTOR_BINARY_DIR="${PROJECT_BINARY_DIR}"
  LAFLECTOR_DEFAULT_DATA_DIR="${LAFLECTOR_DATA_DIR}")
