laflector_add_test(eval_test
  SOURCES assignment_test.cpp csv_io_test.cpp fixtures_test.cpp detection_eval_test.cpp lcm_io_test.cpp plot_test.cpp
          held_apart_split_test.cpp detection_region_test.cpp standing_test.cpp platform_frame_test.cpp
  DEPS laflector::eval)
