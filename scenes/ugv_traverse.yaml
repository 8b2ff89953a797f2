# A UGV's 1 km closed traverse (issue 11): a 250 m square on generated, cratered
# and rocky Mars terrain, driven once around at 0.5 m/s after an 11 s stand
# (10 s alignment), steered by its own estimate. ADIS16488 with all its errors,
# barometer, wheel encoders, and the laser turret at 4 s per revolution. About
# 35 min simulated; summary.json:
# vehicles[0].navigation. Over seeds:
#   build/app/marssim sweep scenes/ugv_traverse.yaml --out DIR --seeds 1-4 --jobs 2
name: ugv_traverse
planet: mars
seed: 1
duration_s: 2100
terrain:
  generate:
    size_m: [300, 300]
    resolution_m: 0.2
    detail: {seed: 9, crater_density_per_km2: 300, rock_area_fraction: 0.02, roughness_rms_m: 0.03}
vehicles:
  - name: ugv
    kind: ugv
    imu: {model: adis16488, rate_hz: 200, position_m: [0.05, 0.0, -0.05]}
    barometer: {rate_hz: 10}
    wheel_encoders: {counts_per_revolution: 4096, rate_hz: 50}
    navigation: {alignment_s: 10}
    mission:
      - {east_north_m: [25, 25], hold_s: 11}
      - {east_north_m: [25, 275], speed_mps: 0.5}
      - {east_north_m: [275, 275], speed_mps: 0.5}
      - {east_north_m: [275, 25], speed_mps: 0.5}
      - {east_north_m: [25, 25], speed_mps: 0.5}
    lasers:
      - name: utm_turret
        mount: turret
        position_m: [0.0, 0.0, -0.2]
        turret_height_m: 0.25
        turret_period_s: 4.0
