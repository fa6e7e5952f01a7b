# laflector-site up on four simulated Hokuyos (laflector-simdevice) through the real MRPT driver.
laflector_add_test(site_up_test SOURCES site_up_test.cpp
  DEPS laflector::lcm_types nlohmann_json::nlohmann_json TIMEOUT 120)
add_dependencies(site_up_test laflector-site laflector-node laflector-tracker laflector-report laflector-simdevice)
