# A swarm of six: four UGVs with turret lasers drive parallel lanes and two
# Mars quadrotors with vertical lasers fly across them, for 60 s, on a
# generated crater field at Jezero map coordinates. The scale scene of
# docs/outputs.md: every cloud streams to disk and each map is inserted once.
# Every key is in docs/scene-format.md.
name: swarm_6
planet: mars
seed: 6
duration_s: 60.0
terrain:
  generate:
    size_m: [200, 200]
    resolution_m: 0.25
    south_west_m: [4598800.0, 1089500.0]
    crs: "IAU_2015:49910"
    base_elevation_m: -2600.0
    detail:
      seed: 3
      crater_density_per_km2: 300
      crater_min_diameter_m: 2
      crater_max_diameter_m: 20
      rock_area_fraction: 0.02
      roughness_rms_m: 0.03
      roughness_max_wavelength_m: 40
vehicles:
  - name: ugv1
    kind: ugv
    imu: {model: adis16488, rate_hz: 200}
    barometer: {rate_hz: 10}
    mission:
      - {east_north_m: [4598860.0, 1089560.0]}
      - {east_north_m: [4598885.0, 1089560.0], speed_mps: 0.5}
    lasers:
      - {name: utm_turret, mount: turret, position_m: [0.0, 0.0, -0.2], turret_height_m: 0.25, turret_period_s: 4.0}
  - name: ugv2
    kind: ugv
    imu: {model: adis16488, rate_hz: 200}
    barometer: {rate_hz: 10}
    mission:
      - {east_north_m: [4598860.0, 1089580.0]}
      - {east_north_m: [4598885.0, 1089580.0], speed_mps: 0.5}
    lasers:
      - {name: utm_turret, mount: turret, position_m: [0.0, 0.0, -0.2], turret_height_m: 0.25, turret_period_s: 4.0}
  - name: ugv3
    kind: ugv
    imu: {model: adis16488, rate_hz: 200}
    barometer: {rate_hz: 10}
    mission:
      - {east_north_m: [4598860.0, 1089600.0]}
      - {east_north_m: [4598885.0, 1089600.0], speed_mps: 0.5}
    lasers:
      - {name: utm_turret, mount: turret, position_m: [0.0, 0.0, -0.2], turret_height_m: 0.25, turret_period_s: 4.0}
  - name: ugv4
    kind: ugv
    imu: {model: adis16488, rate_hz: 200}
    barometer: {rate_hz: 10}
    mission:
      - {east_north_m: [4598860.0, 1089620.0]}
      - {east_north_m: [4598885.0, 1089620.0], speed_mps: 0.5}
    lasers:
      - {name: utm_turret, mount: turret, position_m: [0.0, 0.0, -0.2], turret_height_m: 0.25, turret_period_s: 4.0}
  - name: uav1
    kind: uav
    imu: {model: adis16488, rate_hz: 200}
    barometer: {rate_hz: 10}
    mission:                     # north across the lanes at 10 m, then back 10 m further east
      - {east_north_m: [4598865.0, 1089550.0], agl_m: 10.0}
      - {east_north_m: [4598865.0, 1089630.0], agl_m: 10.0, speed_mps: 2.0}
      - {east_north_m: [4598875.0, 1089630.0], agl_m: 10.0, speed_mps: 2.0}
      - {east_north_m: [4598875.0, 1089550.0], agl_m: 10.0, speed_mps: 2.0}
    lasers:
      - {name: utm_vertical, mount: uav_vertical, position_m: [0.0, 0.0, 0.1]}
  - name: uav2
    kind: uav
    imu: {model: adis16488, rate_hz: 200}
    barometer: {rate_hz: 10}
    mission:
      - {east_north_m: [4598850.0, 1089590.0], agl_m: 12.0}
      - {east_north_m: [4598900.0, 1089590.0], agl_m: 12.0, speed_mps: 2.0}
      - {east_north_m: [4598900.0, 1089610.0], agl_m: 12.0, speed_mps: 2.0}
      - {east_north_m: [4598850.0, 1089610.0], agl_m: 12.0, speed_mps: 2.0}
    lasers:
      - {name: utm_vertical, mount: uav_vertical, position_m: [0.0, 0.0, 0.1]}
