marssim_module(vehicles
  SOURCES src/trajectory.cpp src/physics_world.cpp src/rigid_body.cpp src/ground_contact.cpp src/ugv.cpp
          src/quadrotor.cpp src/mission.cpp src/pilots.cpp src/fleet.cpp
  DEPENDS marssim::core marssim::terrain PkgConfig::BULLET)
