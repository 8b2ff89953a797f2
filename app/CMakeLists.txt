# The composition root: scene loading, world building, the runner, evaluators,
# writers and commands live in libraries so tests can call them directly.
#   marssim_render     the OSG scene graph (render/): layers, cameras, terrain LOD, models; no GL context
#   marssim_app        scenes, worlds, the simulation and its outputs, and its scene graph adapter
#   marssim_offscreen  OSMesa frames: the off-screen renderer, frame writer, render and run commands
#   marssim            the command line (links OSMesa, so its GL calls go to Mesa's off-screen rasteriser)
#   marssim-view       the window (GLX through libglvnd); `marssim view` runs it. One process cannot
#                      have both: OSMesa and libGL export the same GL entry points.
marssim_module(render
  SOURCES render/src/layers.cpp render/src/camera.cpp render/src/frame_spec.cpp render/src/terrain_node.cpp
          render/src/vehicle_models.cpp render/src/scene_graph.cpp
  DEPENDS marssim::core marssim::terrain marssim_osg)
target_include_directories(marssim_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/render/include)

marssim_module(app
  SOURCES src/scene_config.cpp src/vehicle_scene_config.cpp src/world.cpp src/orbital_prior.cpp src/refined_dem.cpp src/runner.cpp src/scans.cpp src/evaluation.cpp src/outputs.cpp
          src/simulation_scene.cpp src/terrain_commands.cpp src/scan_command.cpp src/bench_command.cpp src/bench_mapping.cpp src/bench_scans.cpp src/bench_slam.cpp src/bench_navigation.cpp src/check_command.cpp src/presets_command.cpp
          src/sensor_commands.cpp src/inertial_sensors.cpp src/wheel_encoder_sampler.cpp src/sensor_recorder.cpp src/vehicle_motion.cpp src/truth_streams.cpp src/onboard_navigation.cpp src/true_times.cpp src/navigate_command.cpp src/serve_command.cpp src/replay_command.cpp src/bridge_command.cpp src/link_merge.cpp src/scip_stamps.cpp src/sensor_ports.cpp src/stop_signals.cpp src/finished_run.cpp src/navigation_evaluation.cpp src/summary.cpp src/reference_products.cpp src/clouds_and_maps.cpp src/estimated_products.cpp src/scan_pipeline.cpp
          src/sweep_plan.cpp src/process_pool.cpp src/aggregate.cpp src/navigation_consistency.cpp src/slurm_sweep.cpp src/sweep_command.cpp
          src/mcap_writer.cpp src/mcap_export.cpp src/svg_plot.cpp src/report.cpp
  DEPENDS marssim::core marssim::comm marssim::terrain marssim::sensors marssim::vehicles
          marssim::estimation marssim::render nanoflann::nanoflann nlohmann_json::nlohmann_json)

# OSMesa first: its GL symbols must be found before libGL's (glvnd) at run time.
marssim_module(offscreen
  SOURCES render/src/offscreen_renderer.cpp render/src/frame_writer.cpp render/src/render_command.cpp
          render/src/run_views.cpp render/src/run_command.cpp render/src/bench_render.cpp
  DEPENDS PkgConfig::OSMESA marssim::app marssim::render)
target_include_directories(marssim_offscreen PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/render/include)

add_executable(marssim src/main.cpp src/cli_network.cpp)
# `marssim --version`: the project version and the git revision it was configured from.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE MARSSIM_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT MARSSIM_GIT_REVISION)
  set(MARSSIM_GIT_REVISION "unknown")
endif()
target_compile_definitions(marssim PRIVATE MARSSIM_VERSION="${PROJECT_VERSION}" MARSSIM_GIT_REVISION="${MARSSIM_GIT_REVISION}")
target_link_libraries(marssim PRIVATE PkgConfig::OSMESA marssim::offscreen CLI11::CLI11)
# jemalloc: OctoMap news every 16-byte tree node; glibc's malloc spends as much
# again per node on its chunk header, jemalloc's size classes do not. On the
# 6-vehicle scene: 3.1 GB -> 2.0 GB peak RSS, 55 s -> 43 s (README). ASan brings its own allocator.
if(NOT MARSSIM_SANITIZE)
  target_link_libraries(marssim PRIVATE PkgConfig::JEMALLOC)
endif()

add_executable(marssim-view render/src/view_main.cpp)
target_link_libraries(marssim-view PRIVATE marssim::app CLI11::CLI11)
