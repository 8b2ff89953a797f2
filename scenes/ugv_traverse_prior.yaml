# The UGV's 1 km closed traverse (ugv_traverse.yaml) with an orbital prior
# map (issue 13): the same 250 m square at 0.5 m/s after an 11 s stand, the
# ADIS16488 with all its errors, barometer, wheel encoders and the turret at
# 4 s per revolution, on hummocky terrain: the craters and rocks of
# ugv_traverse.yaml on rolling relief of 0.25 m RMS at wavelengths up to 40 m,
# which a 1 m-post prior resolves. The prior is derived from the terrain: each
# post the mean of the terrain under it (a HiRISE-class DTM, 1 m posts, 0.1 m
# vertical noise). Every 10 s the rover grids what its turret saw into a local
# elevation model, finds it in the prior and fuses its pose where the terrain
# constrains it (estimates/ugv_prior.csv); the filter estimates the gyros'
# scale factors. Its refined DEM: maps/ugv_dem.tif. A CTX-class prior:
# --set prior.post_m=6.
#   build/app/marssim sweep scenes/ugv_traverse_prior.yaml --out DIR --seeds 1-5 --jobs 2
name: ugv_traverse_prior
planet: mars
seed: 1
duration_s: 2100
terrain:
  generate:
    size_m: [300, 300]
    resolution_m: 0.2
    detail: {seed: 9, crater_density_per_km2: 300, rock_area_fraction: 0.02, roughness_rms_m: 0.25,
             roughness_max_wavelength_m: 40}
prior: {post_m: 1.0, vertical_sigma_m: 0.1}
vehicles:
  - name: ugv
    kind: ugv
    imu: {model: adis16488, rate_hz: 200, position_m: [0.05, 0.0, -0.05]}
    barometer: {rate_hz: 10}
    wheel_encoders: {counts_per_revolution: 4096, rate_hz: 50}
    navigation: {alignment_s: 10, estimate_gyro_scale: true, prior_matching: {}}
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
