# MQTT client sink over libmosquitto: a bounded queue, QoS 1, counted drops.
laflector_add_library(mqtt
  SOURCES mqtt_sink.cpp
  DEPS laflector::common PkgConfig::MOSQUITTO Threads::Threads)
