laflector_add_test(cnn_real_test SOURCES cnn_real_test.cpp DEPS laflector::cnn_data TIMEOUT 300)
