# Tracker throughput, latency and memory on one core: build/bench/bench_tracker.
add_executable(bench_tracker bench_tracker.cpp)
target_link_libraries(bench_tracker PRIVATE laflector::tracker_app laflector::sim CLI11::CLI11)
target_compile_options(bench_tracker PRIVATE ${LAFLECTOR_WARNINGS})
set_target_properties(bench_tracker PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)

# The offline job on an hour of a simulated 16-LiDAR, 100-person site: build/bench/bench_long_run.
add_executable(bench_long_run bench_long_run.cpp)
target_link_libraries(bench_long_run PRIVATE laflector::tracker_app laflector::sim CLI11::CLI11)
target_compile_options(bench_long_run PRIVATE ${LAFLECTOR_WARNINGS})
set_target_properties(bench_long_run PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
