laflector_add_test(assignment_core_test SOURCES hungarian_test.cpp DEPS laflector::assignment)
