marssim_module(terrain
  SOURCES src/height_grid.cpp src/dem_io.cpp src/dem_write.cpp src/procedural.cpp src/mesh_io.cpp src/ray_scene.cpp src/reflectance.cpp src/terrain_tiles.cpp src/orbital_prior.cpp
  DEPENDS marssim::core GDAL::GDAL embree)
