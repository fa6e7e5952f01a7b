laflector_add_library(common
  SOURCES skip_counter.cpp strict_yaml.cpp progress.cpp csv.cpp
  DEPS yaml-cpp::yaml-cpp Threads::Threads)
