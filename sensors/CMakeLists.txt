marssim_module(sensors SOURCES src/laser_mount.cpp src/utm30lx.cpp src/imu.cpp src/allan_deviation.cpp src/barometer.cpp src/readout_clock.cpp src/wheel_encoders.cpp
  DEPENDS marssim::core marssim::comm marssim::terrain)
