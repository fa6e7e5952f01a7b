laflector_add_app(cnn-export SOURCES main.cpp DEPS laflector::cnn_data CLI11::CLI11)
