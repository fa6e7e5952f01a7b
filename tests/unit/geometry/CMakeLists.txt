laflector_add_test(polygon_test SOURCES polygon_test.cpp DEPS laflector::geometry)
