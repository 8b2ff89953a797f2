name: scripted_dem
planet: mars
seed: 11
duration_s: 2.0
truth_rate_hz: 100
terrain:
  dem: ../../shared/data/dtm/ares4.cub
  band: 1
  crop_m: [10417000, 749000, 10418000, 750000]
  crop_resolution_m: 1.0
  detail: {seed: 2, crater_density_per_km2: 50, crater_min_diameter_m: 2, crater_max_diameter_m: 40, crater_sfd_slope: 2.0, rock_area_fraction: 0.02, rock_max_diameter_m: 1.5, roughness_rms_m: 0.02, roughness_max_wavelength_m: 20, roughness_hurst: 0.8}
vehicles:
  - name: walker-1
    kind: ugv
    follow_terrain: true
    wheelbase_m: 0.4
    track_m: 0.5
    trajectory:
      - {t_s: 0, east_north_m: [10417500, 749500], agl_m: 0.3, yaw_deg: 0}
      - {t_s: 2, east_north_m: [10417502, 749500], agl_m: 0.3, yaw_deg: 10, pitch_deg: 1, roll_deg: -1}
    imu: {model: adis16488, rate_hz: 100, position_m: [0, 0, 0], ypr_deg: [0, 0, 0], errors: false}
    barometer: {preset: mars, rate_hz: 5, errors: true}
    clock: {offset_s: 0.0, drift_ppm: 5, resolution_s: 0.001, pps: false}
    lasers:
      - name: front
        mount: fixed
        position_m: [0.2, 0, 0.3]
        ypr_deg: [0, 10, 0]
        min_range_m: 0.1
        max_range_m: 30
        first_step: 100
        last_step: 980
        noise: false
      - name: spin
        mount: turret
        turret_period_s: 4
        turret_height_m: 0.3
        turret_initial_angle_deg: 45
        encoder_resolution_deg: 0.1
mapping: {resolution_m: 0.2, max_range_m: 25, prob_hit: 0.7, prob_miss: 0.4}
evaluation: {cloud_overlap: true, overlap_radius_m: 0.1, overlap_min_neighbours: 5, sample_cell_m: 0.05, sample_points_per_cell: 16, sample_max_points: 100000}
frames: {every_s: 1.0, camera: "top", size: 320x240, layers: "terrain,vehicles,clouds,hud"}
