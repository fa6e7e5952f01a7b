laflector_add_test(mrpt_module_test SOURCES module_test.cpp DEPS laflector::mapping laflector::mrpt_client)
add_dependencies(mrpt_module_test laflector-tracker laflector-sim)
