marssim_module(core
  SOURCES src/time.cpp src/rotation.cpp src/frames.cpp src/planet.cpp src/random.cpp
          src/yaml_reader.cpp src/yaml_override.cpp src/parallel.cpp src/pose_track.cpp src/atmosphere.cpp src/text_fields.cpp src/error.cpp src/atomic_file.cpp src/gravity.cpp src/interval.cpp src/chi_square.cpp
  DEPENDS Eigen3::Eigen yaml-cpp Threads::Threads)
