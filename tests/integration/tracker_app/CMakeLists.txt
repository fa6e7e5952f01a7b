laflector_add_test(tracker_cli_test SOURCES tracker_cli_test.cpp DEPS laflector::common TIMEOUT 600)
add_dependencies(tracker_cli_test laflector-tracker laflector-sim laflector-eval)
laflector_add_test(offline_output_test SOURCES offline_output_test.cpp DEPS laflector::common TIMEOUT 600)
add_dependencies(offline_output_test laflector-tracker laflector-sim)
