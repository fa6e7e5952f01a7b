laflector_add_library(detection
  SOURCES clustering.cpp person_detector.cpp detector_factory.cpp detection_pipeline.cpp synthetic_scene.cpp
          lcm_detection_codec.cpp cluster_features.cpp trees_detector.cpp leg_pairing.cpp occupancy_image.cpp
          cnn_detector.cpp moving_sensor.cpp
  DEPS laflector::mapping laflector::sensors laflector::site laflector::common laflector::lcm_types Eigen3::Eigen
       opencv_core opencv_ml opencv_imgproc opencv_dnn)
