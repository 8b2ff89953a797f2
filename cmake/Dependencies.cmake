# Every dependency is a Debian 12 package; see README.md for why each is here.
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(GDAL 3.6 REQUIRED)
find_package(embree 3.13 REQUIRED)
find_package(octomap 1.9 REQUIRED)
find_package(nanoflann REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(PkgConfig REQUIRED)
# Debian's BulletConfig.cmake carries relative include paths; its pkg-config file is right.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet>=3.24)
pkg_check_modules(JEMALLOC REQUIRED IMPORTED_TARGET jemalloc)
if(MARSSIM_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()

add_library(marssim_octomap INTERFACE)
target_include_directories(marssim_octomap SYSTEM INTERFACE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(marssim_octomap INTERFACE ${OCTOMAP_LIBRARIES})

# Rendering: OpenSceneGraph for the scene graph and the window; OSMesa (Mesa's
# llvmpipe) for frames with no display and no GPU.
find_package(OpenSceneGraph 3.6 REQUIRED COMPONENTS osgViewer osgGA osgText osgDB osgUtil)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
add_library(marssim_osg INTERFACE)
target_include_directories(marssim_osg SYSTEM INTERFACE ${OPENSCENEGRAPH_INCLUDE_DIRS})
target_link_libraries(marssim_osg INTERFACE ${OPENSCENEGRAPH_LIBRARIES})
