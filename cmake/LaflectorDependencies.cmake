# All third-party dependencies, found once. Each is a Debian 12 package that
# scripts/setup.sh installs (see README "Dependencies" for what each is for).
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(MRPT 2.5 REQUIRED COMPONENTS maps obs slam bayes hwdrivers tfest gui)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio highgui ml dnn)
find_package(Ceres 2.1 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(BZip2 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(CURL 7.80 REQUIRED)  # InfluxDB sink's HTTP client

# libmosquitto (MQTT out of laflector-report) ships a pkg-config file only.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MOSQUITTO REQUIRED IMPORTED_TARGET libmosquitto)
# Boost.Beast (HTTP + WebSocket for laflector-web) is header-only in Boost 1.74.
find_package(Boost 1.74 REQUIRED)

find_path(LZ4_INCLUDE_DIR lz4frame.h REQUIRED)
find_library(LZ4_LIBRARY lz4 REQUIRED)
add_library(laflector_lz4 INTERFACE)
target_include_directories(laflector_lz4 SYSTEM INTERFACE ${LZ4_INCLUDE_DIR})
target_link_libraries(laflector_lz4 INTERFACE ${LZ4_LIBRARY})

# LCM 1.3.1 ships no CMake config and its pkg-config file needs glib's -dev
# package; the C++ headers do not need glib, so an IMPORTED target is enough.
find_path(LCM_INCLUDE_DIR lcm/lcm-cpp.hpp REQUIRED)
find_library(LCM_LIBRARY lcm REQUIRED)
find_program(LCM_GEN lcm-gen REQUIRED)
add_library(lcm::lcm UNKNOWN IMPORTED)
set_target_properties(lcm::lcm PROPERTIES
  IMPORTED_LOCATION ${LCM_LIBRARY}
  INTERFACE_INCLUDE_DIRECTORIES ${LCM_INCLUDE_DIR})
find_file(LCM_JAR lcm.jar PATHS /usr/share/java /usr/local/share/java)
find_package(Java COMPONENTS Development)

yaml_cpp_target_fixup()
