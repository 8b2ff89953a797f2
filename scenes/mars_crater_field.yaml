# The default scene: a UGV and a Mars-capable quadrotor map a generated crater
# field on the Jezero crater floor (Mars 2000 equirectangular map coordinates,
# IAU_2015:49910, millions of metres), each running the whole on-board stack:
# it aligns 5 s on the ground, then navigates by IMU, barometer and (the UGV)
# wheel encoders, aided by laser SLAM against its own map and by fixes in an
# orbital prior map (a HiRISE-class DTM: 1 m posts, 0.1 m vertical noise,
# derived from the terrain). The UGV drives on its estimate. The quadrotor
# flies, and places its clouds and maps, on truth: its filter does not yet
# hold the tilt its accelerometer bias leaves through a climb and a turn
# (README, "The UAV survey"), and guided by that estimate it would wander off
# in a longer run. Every key is in docs/scene-format.md.
name: mars_crater_field
planet: mars
seed: 42
duration_s: 20.0
terrain:
  generate:
    size_m: [120, 120]
    resolution_m: 0.2
    south_west_m: [4598800.0, 1089500.0]
    crs: "IAU_2015:49910"
    base_elevation_m: -2600.0
    detail:
      seed: 11
      crater_density_per_km2: 3000
      crater_min_diameter_m: 2
      crater_max_diameter_m: 25
      rock_area_fraction: 0.08
      roughness_rms_m: 0.04
      roughness_max_wavelength_m: 40
prior: {post_m: 1.0, vertical_sigma_m: 0.1}
vehicles:
  - name: ugv
    kind: ugv
    imu: {model: adis16488, rate_hz: 200, position_m: [0.05, 0.0, -0.05]}
    barometer: {rate_hz: 10}
    clock: {drift_ppm: 20, offset_s: 1.5}    # free-running: no PPS on Mars
    physics: {preset: jaguar4x4, payload_kg: 5}
    wheel_encoders: {}
    navigation: {alignment_s: 5, laser_odometry: {}, prior_matching: {}}   # steered by its own estimate after a 5 s alignment
    mission:                     # 0.5 m/s east, then north; it starts on clear ground (the lane 1 m north crosses rocks)
      - {east_north_m: [4598850.0, 1089549.0], hold_s: 5}
      - {east_north_m: [4598856.0, 1089549.0], speed_mps: 0.5}
      - {east_north_m: [4598856.0, 1089553.0], speed_mps: 0.5}
    lasers:
      - name: utm_turret
        mount: turret
        position_m: [0.0, 0.0, -0.2]
        turret_height_m: 0.25
        turret_period_s: 8.0
  - name: uav
    kind: uav
    imu: {model: adis16488, rate_hz: 200, position_m: [0.05, 0.0, -0.05]}
    barometer: {rate_hz: 10}
    clock: {drift_ppm: 20, offset_s: 1.5}    # free-running: no PPS on Mars
    physics: {preset: mars_quad}
    navigation: {alignment_s: 5, guidance: truth, map_poses: truth, laser_odometry: {}, prior_matching: {}}
    mission:                     # on its feet 6 s, then up to 10 m above ground and east at 2 m/s
      - {east_north_m: [4598840.0, 1089560.0], hold_s: 6}
      - {east_north_m: [4598840.0, 1089560.0], agl_m: 10.0, speed_mps: 2.0}
      - {east_north_m: [4598880.0, 1089560.0], agl_m: 10.0, speed_mps: 2.0}
    lasers:
      - name: utm_vertical
        mount: uav_vertical
        position_m: [0.0, 0.0, 0.1]
frames:                          # PNGs in OUT/frames/ at 0, 10 and 20 s (docs/rendering.md)
  every_s: 10
  camera: orbit
  size: 1280x720
