find_package(benchmark REQUIRED)
add_executable(bench_detection bench_detection.cpp)
target_link_libraries(bench_detection PRIVATE laflector::detection laflector::sensors laflector::testing benchmark::benchmark)
target_compile_options(bench_detection PRIVATE ${LAFLECTOR_WARNINGS})
