# Laser odometry on a featureless plain (issue 13): a bare plane, no craters,
# rocks or roughness. The turret's sweeps fix height, roll and pitch and
# nothing else: every sweep reports "degenerate: free x, y, yaw"
# (estimates/ugv_sweeps.csv), those directions are neither moved nor fused,
# and the horizontal uncertainty grows as the wheels' odometry lets it.
# A 200 m drive north at 0.5 m/s after the 11 s stand (10 s alignment).
name: plain_degenerate
planet: mars
seed: 1
duration_s: 420
terrain:
  generate: {size_m: [120, 260], resolution_m: 0.25}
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
