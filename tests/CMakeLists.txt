include(GoogleTest)

# Test data that nobody here wrote lives in ../shared/data beside the checkout.
set(MARSSIM_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Folder of the shared real data")

add_library(marssim_test_support STATIC support/test_support.cpp support/warning_guard.cpp)
target_include_directories(marssim_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(marssim_test_support PUBLIC GTest::gtest marssim::core)
target_compile_definitions(marssim_test_support PUBLIC
  MARSSIM_BINARY="$<TARGET_FILE:marssim>"
  MARSSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MARSSIM_SHARED_DATA_DIR="${MARSSIM_SHARED_DATA_DIR}")
add_dependencies(marssim_test_support marssim)

# The sanitizer build ignores the leaks inside Mesa (support/lsan_suppressions.txt);
# child processes (the marssim executable run by tests) inherit the setting.
set(MARSSIM_TEST_ENVIRONMENT "")
if(MARSSIM_SANITIZE)
  set(MARSSIM_TEST_ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/support/lsan_suppressions.txt:print_suppressions=0")
endif()

# marssim_test(NAME SOURCES... LIBS...): one executable per test file.
# WHOLE: one CTest test for the whole file (scenario fixtures that run a scene once).
function(marssim_test name)
  cmake_parse_arguments(ARG "WHOLE" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE marssim_test_support ${ARG_LIBS})
  if(ARG_WHOLE)
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES TIMEOUT 900 ENVIRONMENT "${MARSSIM_TEST_ENVIRONMENT}")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ENVIRONMENT "${MARSSIM_TEST_ENVIRONMENT}")
  endif()
endfunction()

# The warning guard (support/warning_guard.cpp) must fail a test that warns unexpectedly.
add_executable(support_warning_guard_test support/warning_guard_test.cpp)
target_link_libraries(support_warning_guard_test PRIVATE marssim_test_support marssim_octomap)
add_test(NAME support_warning_guard_fails_on_warning
         COMMAND support_warning_guard_test --gtest_filter=WarningGuard.UnexpectedOctomapWarningFailsTheTest)
set_tests_properties(support_warning_guard_fails_on_warning PROPERTIES WILL_FAIL TRUE)
add_test(NAME support_warning_guard_passes_expected
         COMMAND support_warning_guard_test --gtest_filter=WarningGuard.ExpectedWarningPasses)

foreach(t time rotation frames random yaml_reader yaml_override parallel pose_track atmosphere text_fields error atomic_file gravity interval chi_square)
  marssim_test(core_${t}_test SOURCES core/${t}_test.cpp LIBS marssim::core)
endforeach()
marssim_test(comm_laser_scan_test SOURCES comm/laser_scan_test.cpp LIBS marssim::comm)
marssim_test(comm_wire_test SOURCES comm/wire_test.cpp LIBS marssim::comm)
marssim_test(comm_laser_mount_geometry_test SOURCES comm/laser_mount_geometry_test.cpp LIBS marssim::comm)
marssim_test(comm_record_test SOURCES comm/record_test.cpp LIBS marssim::comm)
marssim_test(comm_wire_link_test SOURCES comm/wire_link_test.cpp LIBS marssim::comm)
marssim_test(comm_frame_stream_test SOURCES comm/frame_stream_test.cpp LIBS marssim::comm)
marssim_test(comm_fixed_layout_test SOURCES comm/fixed_layout_test.cpp LIBS marssim::comm)
marssim_test(comm_scip_reader_test SOURCES comm/scip_reader_test.cpp LIBS marssim::comm)
marssim_test(comm_stream_server_test SOURCES comm/stream_server_test.cpp LIBS marssim::comm)
marssim_test(comm_scip_test SOURCES comm/scip_test.cpp LIBS marssim::comm)

# `marssim serve` and `replay` driven over TCP the way a user's controller does
# it, with Python's standard library only (docs/protocol.md): app/NAME.py on the bus scene.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
function(marssim_python_test name)
  add_test(NAME app_${name}
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/app/${name}.py $<TARGET_FILE:marssim>
                   ${PROJECT_SOURCE_DIR}/scenes/vw_bus.yaml ${CMAKE_CURRENT_BINARY_DIR}/${name}_work)
  set_tests_properties(app_${name} PROPERTIES TIMEOUT 900 ENVIRONMENT "${MARSSIM_TEST_ENVIRONMENT}" ${ARGN})
endfunction()
marssim_python_test(serve_test)
marssim_python_test(scip_test)
marssim_python_test(replay_test)
marssim_python_test(bridge_test)
marssim_python_test(serve_load_test RUN_SERIAL TRUE)  # it times the run: alone

# Fuzz targets (fuzz/*_fuzz.cpp, each an LLVMFuzzerTestOneInput): every test run
# gives each a bounded mutation run of MARSSIM_FUZZ_SECONDS from its seed corpus
# (fuzz/corpus/NAME/) with fuzz/fuzz_driver.cpp. With clang and
# MARSSIM_LIBFUZZER=ON they are libFuzzer binaries instead, for long local runs:
#   CXX=clang++ cmake -S . -B build-fuzz -DMARSSIM_SANITIZE=ON -DMARSSIM_LIBFUZZER=ON
#   cmake --build build-fuzz --target scene_fuzz && build-fuzz/tests/scene_fuzz -max_total_time=600 \
#     build-fuzz/tests/fuzz_corpus/scene_fuzz tests/fuzz/corpus/scene
set(MARSSIM_FUZZ_SECONDS 15 CACHE STRING "Seconds each fuzz test runs")
function(marssim_fuzz name)
  cmake_parse_arguments(ARG "" "SOURCE;DRIVER;CORPUS" "LIBS" ${ARGN})
  if(MARSSIM_LIBFUZZER)
    # libFuzzer adds what it finds to its first corpus folder: a copy in the build tree.
    add_executable(${name} ${ARG_SOURCE})
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    set(found ${CMAKE_CURRENT_BINARY_DIR}/fuzz_corpus/${name})
    file(MAKE_DIRECTORY ${found})
    set(run -max_total_time=${MARSSIM_FUZZ_SECONDS} -seed=1 ${found})
    if(ARG_CORPUS)
      list(APPEND run ${CMAKE_CURRENT_SOURCE_DIR}/${ARG_CORPUS})
    endif()
  else()
    add_executable(${name} ${ARG_SOURCE} ${ARG_DRIVER})
    set(run ${MARSSIM_FUZZ_SECONDS} 1)
    if(ARG_CORPUS)
      set(run ${CMAKE_CURRENT_SOURCE_DIR}/${ARG_CORPUS} ${run})
    endif()
  endif()
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  add_test(NAME fuzz_${name} COMMAND ${name} ${run})
  set_tests_properties(fuzz_${name} PROPERTIES TIMEOUT 300 ENVIRONMENT "${MARSSIM_TEST_ENVIRONMENT}")
endfunction()
# The wire decoder's driver makes its own seeds (valid frames) and mends CRCs.
marssim_fuzz(wire_fuzz SOURCE comm/wire_fuzz.cpp DRIVER comm/wire_fuzz_driver.cpp LIBS marssim::comm marssim::core)
marssim_fuzz(scene_fuzz SOURCE fuzz/scene_fuzz.cpp DRIVER fuzz/fuzz_driver.cpp CORPUS fuzz/corpus/scene LIBS marssim::app)
marssim_fuzz(dem_fuzz SOURCE fuzz/dem_fuzz.cpp DRIVER fuzz/fuzz_driver.cpp CORPUS fuzz/corpus/dem LIBS marssim::terrain)
marssim_fuzz(mesh_fuzz SOURCE fuzz/mesh_fuzz.cpp DRIVER fuzz/fuzz_driver.cpp CORPUS fuzz/corpus/mesh LIBS marssim::terrain)
foreach(t height_grid dem_io raster_write procedural mesh ray_scene orbital_prior)
  marssim_test(terrain_${t}_test SOURCES terrain/${t}_test.cpp LIBS marssim::terrain)
endforeach()
foreach(t laser_mount utm30lx utm30lx_echoes utm30lx_roof_edge beam_footprint echo_formation dust imu barometer readout_clock wheel_encoders)
  marssim_test(sensors_${t}_test SOURCES sensors/${t}_test.cpp LIBS marssim::sensors)
endforeach()
foreach(t trajectory physics_world mission pilots fleet)
  marssim_test(vehicles_${t}_test SOURCES vehicles/${t}_test.cpp LIBS marssim::vehicles marssim::terrain)
endforeach()
foreach(t scan_projection scan_placer occupancy_mapper surface_map scan_registration laser_odometry prior_map height_cells prior_matching strapdown_ins navigation_filter navigation_filter_banking navigation_aids delayed_fusion onboard_stack)
  marssim_test(estimation_${t}_test SOURCES estimation/${t}_test.cpp LIBS marssim::estimation)
endforeach()
foreach(t scene_config runner evaluation outputs cli bad_input_catalogue render_cli probe terrain_info sensor_commands navigate laser_odometry_run prior_matching_run)
  marssim_test(app_${t}_test SOURCES app/${t}_test.cpp LIBS marssim::app)
endforeach()
# Units private to the runner (app/src), tested through their own headers.
foreach(t inertial_sensors inertial_navigation truth_streams true_times navigation_evaluation navigation_consistency onboard_navigation refined_dem link_merge scip_stamps sweep_plan process_pool aggregate slurm_sweep svg_plot report)
  marssim_test(app_${t}_test SOURCES app/${t}_test.cpp LIBS marssim::app)
  target_include_directories(app_${t}_test PRIVATE ${PROJECT_SOURCE_DIR}/app/src)
endforeach()
target_compile_definitions(app_report_test PRIVATE MARSSIM_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")
# MCAP files read back by a reader written apart from the writer.
add_library(marssim_mcap_support STATIC support/mcap_reader.cpp)
target_include_directories(marssim_mcap_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(marssim_mcap_support PUBLIC marssim::comm)
foreach(t mcap_writer mcap_export)
  marssim_test(app_${t}_test SOURCES app/${t}_test.cpp LIBS marssim::app marssim_mcap_support)
  target_include_directories(app_${t}_test PRIVATE ${PROJECT_SOURCE_DIR}/app/src)
endforeach()
# `marssim sweep` and `marssim aggregate` end to end, on a scene of a fraction of a second.
marssim_test(app_sweep_command_test SOURCES app/sweep_command_test.cpp LIBS marssim::app)
# Rendering: pure parsers, then scene graphs drawn off-screen (no DISPLAY, Mesa's llvmpipe).
add_library(marssim_image_support STATIC support/image_support.cpp)
target_include_directories(marssim_image_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(marssim_image_support PUBLIC GTest::gtest marssim_osg)
foreach(t layers camera frame_spec)
  marssim_test(render_${t}_test SOURCES render/${t}_test.cpp LIBS marssim::render)
endforeach()
foreach(t offscreen_renderer terrain_node scene_graph)
  marssim_test(render_${t}_test SOURCES render/${t}_test.cpp LIBS PkgConfig::OSMESA marssim::offscreen marssim_image_support)
endforeach()

marssim_test(app_view_window_test WHOLE SOURCES app/view_window_test.cpp LIBS marssim_image_support)
add_dependencies(app_view_window_test marssim-view)

marssim_test(scenario_vw_bus_test WHOLE SOURCES scenarios/vw_bus_test.cpp LIBS marssim::app marssim_image_support)
marssim_test(scenario_vw_bus_render_test WHOLE SOURCES scenarios/vw_bus_render_test.cpp
             LIBS PkgConfig::OSMESA marssim::offscreen marssim_image_support)
marssim_test(scenario_mars_default_test WHOLE SOURCES scenarios/mars_default_test.cpp LIBS marssim::app)
marssim_test(scenario_ares4_far_test WHOLE SOURCES scenarios/ares4_far_test.cpp LIBS marssim::app)

# The rover's code must not reach for simulator libraries, in its link closure
# (cmake/CheckEstimationDependencies.cmake) nor in its includes (this test).
add_test(NAME estimation_include_check
  COMMAND ${CMAKE_COMMAND} -DDIR=${PROJECT_SOURCE_DIR}/estimation -P ${CMAKE_CURRENT_SOURCE_DIR}/estimation/check_includes.cmake)
