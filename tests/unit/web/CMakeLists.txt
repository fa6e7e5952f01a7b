laflector_add_test(web_test SOURCES dashboard_state_test.cpp web_server_test.cpp assets_test.cpp DEPS laflector::web TIMEOUT 120)
