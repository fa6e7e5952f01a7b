laflector_add_test(platform_test SOURCES pose_provider_test.cpp DEPS laflector::platform)
