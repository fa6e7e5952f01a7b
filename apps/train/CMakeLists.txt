laflector_add_app(train SOURCES main.cpp DEPS laflector::training)
