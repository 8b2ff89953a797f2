# The Mars quadrotor's 1 km survey with an orbital prior map (issue 13): it
# stands on its feet 11 s (10 s alignment), climbs to 10 m and flies a
# lawnmower of eight 110 m lanes 15 m apart at 2 m/s, its vertical laser
# scanning a swath below it, over the hummocky terrain of
# ugv_traverse_prior.yaml. ADIS16488 with all its errors and the barometer;
# every 4 s (its unaided velocity would smear a longer window) it grids the
# swath it saw into a local elevation model and finds it in a 1 m-post prior
# derived from the terrain (0.1 m vertical noise), which fixes its pose where
# the terrain constrains it, the tilt about the track together with its
# vertical velocity (estimates/uav_prior.csv). Guided by its estimate; its
# clouds and maps are placed on truth (map_poses: truth), since its estimate
# still runs off (README, "The UAV survey") and maps on an estimate kilometres
# off smear into gigabytes of OctoMap. About 10 min simulated; a vehicle that
# leaves the DEM stops there (summary.json: faults).
#   build/app/marssim sweep scenes/uav_survey_prior.yaml --out DIR --seeds 1-5 --jobs 2
name: uav_survey_prior
planet: mars
seed: 1
duration_s: 600
terrain:
  generate:
    size_m: [180, 160]
    resolution_m: 0.2
    detail: {seed: 9, crater_density_per_km2: 300, rock_area_fraction: 0.02, roughness_rms_m: 0.25,
             roughness_max_wavelength_m: 40}
prior: {post_m: 1.0, vertical_sigma_m: 0.1}
vehicles:
  - name: uav
    kind: uav
    imu: {model: adis16488, rate_hz: 200}
    barometer: {rate_hz: 10}
    navigation: {alignment_s: 10, map_poses: truth, prior_matching: {window_s: 4}}
    mission:
      - {east_north_m: [30, 30], hold_s: 11}
      - {east_north_m: [30, 30], agl_m: 10, speed_mps: 1.0}
      - {east_north_m: [30, 135], agl_m: 10, speed_mps: 2.0}
      - {east_north_m: [45, 135], agl_m: 10, speed_mps: 2.0}
      - {east_north_m: [45, 25], agl_m: 10, speed_mps: 2.0}
      - {east_north_m: [60, 25], agl_m: 10, speed_mps: 2.0}
      - {east_north_m: [60, 135], agl_m: 10, speed_mps: 2.0}
      - {east_north_m: [75, 135], agl_m: 10, speed_mps: 2.0}
      - {east_north_m: [75, 25], agl_m: 10, speed_mps: 2.0}
      - {east_north_m: [90, 25], agl_m: 10, speed_mps: 2.0}
      - {east_north_m: [90, 135], agl_m: 10, speed_mps: 2.0}
      - {east_north_m: [105, 135], agl_m: 10, speed_mps: 2.0}
      - {east_north_m: [105, 25], agl_m: 10, speed_mps: 2.0}
      - {east_north_m: [120, 25], agl_m: 10, speed_mps: 2.0}
      - {east_north_m: [120, 135], agl_m: 10, speed_mps: 2.0}
      - {east_north_m: [135, 135], agl_m: 10, speed_mps: 2.0}
      - {east_north_m: [135, 25], agl_m: 10, speed_mps: 2.0}
    lasers:
      - {name: utm_vertical, mount: uav_vertical, position_m: [0.0, 0.0, 0.1]}
