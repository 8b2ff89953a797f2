# Fails when any estimation/ source includes a simulator library header, or
# names the truth a run keeps for its evaluators: the truth message
# (comm::TruthPose) or a delivery's true time (comm::Delivery::t_true).
file(GLOB_RECURSE sources "${DIR}/*.cpp" "${DIR}/*.hpp")
foreach(f IN LISTS sources)
  file(STRINGS "${f}" truth REGEX "TruthPose|t_true")
  if(truth)
    list(GET truth 0 first)
    message(FATAL_ERROR "${f}: on-board code reads simulator truth: ${first}")
  endif()
  file(STRINGS "${f}" lines REGEX "^[ \t]*#[ \t]*include")
  foreach(line IN LISTS lines)
    if(line MATCHES "embree|bullet|Bullet|btBullet|gdal|ogr_|cpl_|osg|marssim/(terrain|sensors|vehicles|app)/")
      message(FATAL_ERROR "${f}: on-board code includes a simulator header: ${line}")
    endif()
  endforeach()
endforeach()
list(LENGTH sources n)
message(STATUS "estimation/: ${n} files include no simulator header and read no truth")
