marssim_module(comm SOURCES src/laser_scan.cpp src/laser_mount_geometry.cpp src/wire.cpp DEPENDS marssim::core Eigen3::Eigen)
