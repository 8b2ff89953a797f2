# The Mars quadrotor's own navigation on a survey (issue 11): it stands on its
# feet 11 s (10 s alignment: levelling, zero-velocity and zero-rate updates),
# climbs to 10 m, and flies a lawnmower of seven 60 m lanes 10 m apart at
# 2 m/s, about 5 min, its vertical laser scanning the ground. ADIS16488 with
# all its errors and the barometer; nothing aids its horizontal position, so
# that drifts as free inertial navigation does, while the barometer holds its
# height. Guided by truth (guidance: truth): guided by that estimate it would
# wander off as its estimate does. Its clouds and maps are placed on truth too
# (map_poses: truth): on an estimate kilometres off they would smear into
# gigabytes of OctoMap. summary.json: vehicles[0].navigation
# (vertical_rms_m, final_horizontal_error_m against final_horizontal_sigma_m).
name: uav_survey
planet: mars
seed: 1
duration_s: 320
terrain:
  generate: {size_m: [100, 100], resolution_m: 0.25, detail: {seed: 7, roughness_rms_m: 0.02}}
vehicles:
  - name: uav
    kind: uav
    imu: {model: adis16488, rate_hz: 200}
    barometer: {rate_hz: 10}
    navigation: {alignment_s: 10, guidance: truth, map_poses: truth}
    mission:
      - {east_north_m: [20, 20], hold_s: 11}
      - {east_north_m: [20, 20], agl_m: 10, speed_mps: 1.0}
      - {east_north_m: [20, 80], agl_m: 10, speed_mps: 2.0}
      - {east_north_m: [30, 80], agl_m: 10, speed_mps: 2.0}
      - {east_north_m: [30, 20], agl_m: 10, speed_mps: 2.0}
      - {east_north_m: [40, 20], agl_m: 10, speed_mps: 2.0}
      - {east_north_m: [40, 80], agl_m: 10, speed_mps: 2.0}
      - {east_north_m: [50, 80], agl_m: 10, speed_mps: 2.0}
      - {east_north_m: [50, 20], agl_m: 10, speed_mps: 2.0}
      - {east_north_m: [60, 20], agl_m: 10, speed_mps: 2.0}
      - {east_north_m: [60, 80], agl_m: 10, speed_mps: 2.0}
      - {east_north_m: [70, 80], agl_m: 10, speed_mps: 2.0}
      - {east_north_m: [70, 20], agl_m: 10, speed_mps: 2.0}
      - {east_north_m: [80, 20], agl_m: 10, speed_mps: 2.0}
      - {east_north_m: [80, 80], agl_m: 10, speed_mps: 2.0}
    lasers:
      - {name: utm_vertical, mount: uav_vertical, position_m: [0.0, 0.0, 0.1]}
