# The composition root: scene loading, world building, the runner, evaluators,
# writers and commands live in a library so tests can call them directly.
marssim_module(app
  SOURCES src/scene_config.cpp src/world.cpp src/runner.cpp src/scans.cpp src/evaluation.cpp src/outputs.cpp
          src/terrain_commands.cpp src/scan_command.cpp src/bench_command.cpp src/run_command.cpp src/sensor_commands.cpp src/sensor_streams.cpp
  DEPENDS marssim::core marssim::comm marssim::terrain marssim::sensors marssim::vehicles
          marssim::estimation nanoflann::nanoflann nlohmann_json::nlohmann_json)

add_executable(marssim src/main.cpp)
target_link_libraries(marssim PRIVATE marssim::app CLI11::CLI11)
