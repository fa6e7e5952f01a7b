find_package(nlohmann_json 3 REQUIRED)
laflector_add_test(trajectory_scores_test SOURCES trajectory_scores_test.cpp DEPS nlohmann_json::nlohmann_json TIMEOUT 600)
add_dependencies(trajectory_scores_test laflector-sim laflector-map laflector-tracker laflector-eval)
