laflector_add_test(same_site_test SOURCES same_site_test.cpp DEPS laflector::mapping TIMEOUT 300)
add_dependencies(same_site_test laflector-sim laflector-tracker laflector-view laflector-calibrate laflector-map
                 laflector-import)
