laflector_add_app(site SOURCES main.cpp DEPS laflector::site_runner)
