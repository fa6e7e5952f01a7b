# Ego-motion / localization cost and accuracy on the simulated robot: build/bench/bench_platform.
add_executable(bench_platform bench_platform.cpp)
target_link_libraries(bench_platform PRIVATE laflector::platform laflector::sim laflector::sensors opencv_core opencv_imgcodecs)
target_compile_options(bench_platform PRIVATE ${LAFLECTOR_WARNINGS})
set_target_properties(bench_platform PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
