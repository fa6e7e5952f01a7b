# Recording readers keep their heavy headers (MRPT, sqlite, compression) in
# .cpp files; only scan.h / scan_source.h are widely included.
laflector_add_library(sensors
  SOURCES scan.cpp lcm_scan_codec.cpp
          byte_io.cpp scan_hygiene.cpp ros_laser_scan.cpp zip_reader.cpp
          ros_odometry.cpp lcm_odometry_codec.cpp odometry_reader.cpp ros2_odometry.cpp
          ros1_bag.cpp ros1_bag_source.cpp ros1_bag_writer.cpp
          ros2_bag_source.cpp rawlog.cpp lcm_log_source.cpp recording.cpp site_resolver.cpp
  DEPS laflector::common laflector::geometry laflector::site laflector::lcm_types laflector::mrpt_client Eigen3::Eigen)
# MRPT rawlogs: rawlog.cpp calls liblaflector_mrpt.so (src/mrpt_module).
target_link_libraries(laflector_sensors PRIVATE
  SQLite::SQLite3 BZip2::BZip2 laflector_lz4 ZLIB::ZLIB)

# Live sources (LCM, MRPT hwdrivers) and the simulated room/device: a library
# of their own so that file readers do not drag in MRPT hwdrivers.
laflector_add_library(sensors_live
  SOURCES lcm_live_source.cpp sim_room.cpp sim_hokuyo_device.cpp hwdriver_source.cpp
  DEPS laflector::sensors Threads::Threads mrpt::hwdrivers mrpt::obs)
