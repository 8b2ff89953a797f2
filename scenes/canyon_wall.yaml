# Laser odometry beside a single steep wall (issue 13), Valles Marineris
# style: a bare plain and one straight basalt wall 60 m tall running north,
# 8 m east of the UGV's path. The wall fixes the east position and the
# heading, the plain the height, roll and pitch; nothing fixes the position
# along the wall: every sweep reports "degenerate: free x" (N's x is north;
# estimates/ugv_sweeps.csv) and the along-wall uncertainty grows as the
# wheels' odometry lets it. A 200 m drive north at 0.5 m/s after the 11 s stand.
name: canyon_wall
planet: mars
seed: 1
duration_s: 420
terrain:
  generate: {size_m: [120, 260], resolution_m: 0.25}
meshes:
  - name: wall
    file: models/canyon_wall.obj
    east_north_m: [70, 130]
    yaw_deg: 90          # model x (along the wall) north, its face (model −y) toward the path in the west
    material: basalt
vehicles:
  - name: ugv
    kind: ugv
    imu: {model: adis16488, rate_hz: 200, position_m: [0.05, 0.0, -0.05]}
    barometer: {rate_hz: 10}
    wheel_encoders: {counts_per_revolution: 4096, rate_hz: 50}
    navigation: {alignment_s: 10, laser_odometry: {}}
    mission:
      - {east_north_m: [60, 25], hold_s: 11}
      - {east_north_m: [60, 225], speed_mps: 0.5}
    lasers:
      - name: utm_turret
        mount: turret
        position_m: [0.0, 0.0, -0.2]
        turret_height_m: 0.25
        turret_period_s: 4.0
