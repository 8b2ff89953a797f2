# On-board code: links only core, comm, Eigen and OctoMap (checked by
# cmake/CheckEstimationDependencies.cmake and tests/estimation/dependency_test).
marssim_module(estimation SOURCES src/scan_projection.cpp src/scan_placer.cpp src/occupancy_mapper.cpp src/octree_update.cpp src/ray_keys.cpp src/surface_map.cpp src/scan_registration.cpp src/laser_odometry.cpp src/prior_map.cpp src/height_cells.cpp src/prior_matching.cpp src/strapdown_ins.cpp src/navigation_filter.cpp src/navigation_aids.cpp src/delayed_fusion.cpp src/alignment.cpp src/onboard_stack.cpp
  DEPENDS marssim::core marssim::comm marssim_octomap)
