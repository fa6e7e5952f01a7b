laflector_add_app(detect SOURCES main.cpp DEPS laflector::detect_app)
