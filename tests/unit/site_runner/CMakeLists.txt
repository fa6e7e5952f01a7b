laflector_add_test(site_runner_test SOURCES site_runner_test.cpp DEPS laflector::site_runner TIMEOUT 60)
