# A UGV's own navigation in the run, guided by its estimate: it stands 11 s (its 10 s
# alignment: levelling, then zero-velocity and zero-rate updates), then drives
# 20 m east at 0.5 m/s. Its on-board stack takes the IMU, barometer and wheel
# encoder messages as they leave the wire; the run writes its estimate
# (trajectories/ugv_estimate.tum, estimates/ugv.csv) and scores it against
# truth (summary.json: vehicles[0].navigation). Set imu.errors to false for
# the ideal sensor, or vary the seed (--seed N) for the IMU's error draws.
name: ugv_navigation_drive
planet: mars
seed: 3
duration_s: 50
terrain:
  generate: {size_m: [60, 60], resolution_m: 0.2, detail: {seed: 2, roughness_rms_m: 0.01}}
vehicles:
  - name: ugv
    kind: ugv
    imu: {model: adis16488, rate_hz: 200, position_m: [0.05, 0.0, -0.05]}
    barometer: {rate_hz: 10}
    wheel_encoders: {counts_per_revolution: 4096, rate_hz: 50}
    navigation: {alignment_s: 10}
    mission:
      - {east_north_m: [15, 30], hold_s: 11}
      - {east_north_m: [35, 30], speed_mps: 0.5}
