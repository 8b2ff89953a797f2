# The physics issue's 200 m course with the UGV's own navigation (issue 11's
# accuracy figures): a 50 m square on generated, cratered and rocky Mars
# terrain, driven once around from its south-west corner at 0.5 m/s after an
# 11 s stand (10 s alignment). ADIS16488 with all its errors, barometer, wheel
# encoders; the stack aids with zero-velocity and zero-rate updates, the
# non-holonomic constraints and the wheels' forward speed. Guided by its
# estimate (closed loop; --set vehicles.0.navigation.guidance=truth for a sensor study).
# summary.json: vehicles[0].navigation; over seeds:
#   build/app/marssim sweep scenes/ugv_course_200m.yaml --out DIR --seeds 1-10 --jobs 2
name: ugv_course_200m
planet: mars
seed: 1
duration_s: 440
terrain:
  generate:
    size_m: [80, 80]
    resolution_m: 0.2
    detail: {seed: 5, crater_density_per_km2: 400, rock_area_fraction: 0.02, roughness_rms_m: 0.03}
vehicles:
  - name: ugv
    kind: ugv
    imu: {model: adis16488, rate_hz: 200, position_m: [0.05, 0.0, -0.05]}
    barometer: {rate_hz: 10}
    wheel_encoders: {counts_per_revolution: 4096, rate_hz: 50}
    navigation: {alignment_s: 10}
    mission:
      - {east_north_m: [15, 15], hold_s: 11}
      - {east_north_m: [15, 65], speed_mps: 0.5}
      - {east_north_m: [65, 65], speed_mps: 0.5}
      - {east_north_m: [65, 15], speed_mps: 0.5}
      - {east_north_m: [15, 15], speed_mps: 0.5}
