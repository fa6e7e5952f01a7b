find_package(nlohmann_json 3 REQUIRED)
laflector_add_library(eval
  SOURCES csv_io.cpp assignment.cpp sequence.cpp clear_mot.cpp identity.cpp hota.cpp petra.cpp
          criteria.cpp standing.cpp evaluate.cpp lcm_io.cpp eval_app.cpp detection_eval.cpp plot.cpp held_apart_split.cpp
          platform_frame.cpp
  DEPS laflector::assignment laflector::common laflector::lcm_types nlohmann_json::nlohmann_json CLI11::CLI11
       opencv_core opencv_imgproc opencv_imgcodecs)
