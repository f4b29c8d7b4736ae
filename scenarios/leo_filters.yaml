# The Kalman-filter comparison with the raw attitude from the physical GPS chain: the LEO
# closed loop of leo_closed_loop.yaml (solar panel and boom multipath, 2.5 mm noise), its raw
# LS attitude fed to the four filters. The multipath filters' generator is the one identified
# from that scenario's 24 h raw error (`gpsatt identify` with a white floor: a_mp 0.988,
# b_mp 0.0362 deg, white 0.0728 deg); the simple filters take the whole raw error (0.205 deg).
# Process noise: the paper protocol's values of paper_kinematic/paper_dynamical.yaml; tune
# them for this chain with `gpsatt tune scenarios/leo_filters.yaml --protocol from_data`.
name: leo_filters
seed: 1
duration_s: 86400
gps:
  start: {date: "2020-01-01T00:00:00"}
  constellation: {source: builtin}
  platform: {type: leo, altitude_km: 800, inclination_deg: 98.6}
multipath:
  - {type: preset, name: leo_spacecraft}
receiver:
  phase_noise_std_mm: 2.5
raw_attitude: {source: gps}
estimators:
  - {name: simple_kin, type: simple_kinematic, process_noise_std_deg: 0.01501,
     measurement_noise_std_deg: 0.205}
  - {name: multipath_kin, type: multipath_kinematic, process_noise_std_deg: 0.01501,
     measurement_noise_std_deg: 0.0728, a_mp: 0.988, b_mp_deg: 0.0362}
  - {name: simple_dyn, type: simple_dynamical, process_noise_std_nm: 1.828e-5,
     inertia_error_percent: 10, measurement_noise_std_deg: 0.205}
  - {name: multipath_dyn, type: multipath_dynamical, process_noise_std_nm: 1.828e-5,
     inertia_error_percent: 10, measurement_noise_std_deg: 0.0728, a_mp: 0.988, b_mp_deg: 0.0362}
output: {observations: false}
