laflector_add_app(web SOURCES main.cpp DEPS laflector::web CLI11::CLI11)
