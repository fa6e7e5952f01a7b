laflector_add_test(common_test SOURCES strict_yaml_test.cpp skip_counter_test.cpp csv_test.cpp task_pool_test.cpp fixed_format_test.cpp DEPS laflector::common)
