laflector_add_test(mqtt_test SOURCES mqtt_test.cpp DEPS laflector::mqtt PkgConfig::MOSQUITTO TIMEOUT 120)
