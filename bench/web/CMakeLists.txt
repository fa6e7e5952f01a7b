# Dashboard latency TRACKS -> WebSocket client / page: build/bench/bench_web_latency.
add_executable(bench_web_latency bench_web_latency.cpp)
target_link_libraries(bench_web_latency PRIVATE laflector::testing laflector::lcm_types lcm::lcm nlohmann_json::nlohmann_json)
target_compile_options(bench_web_latency PRIVATE ${LAFLECTOR_WARNINGS})
set_target_properties(bench_web_latency PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
add_dependencies(bench_web_latency laflector-web)
