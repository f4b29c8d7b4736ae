# Real two-antenna data: two Septentrio mosaic-X5 receivers on a static baseline of about 1 m,
# 5 min at 1 Hz, RINEX 3.04 (MatRTKLIB's example data, MIT; tests/data/real/README.md). The
# receiver software runs on the recorded GPS L1 C/A carrier phases: the heading of the baseline
# base → rover (clockwise from north) by the single-axis search and LS, with the two
# receivers' clock difference an unknown each epoch, and the four filters on it.
# The baseline's length and tilt are configuration: 0.98885 m horizontal and 7.7 mm up, from
# gpsatt's own 3-D LS solution on these files (--set receiver.software.solution=baseline_3d
# reports recorded.baseline_length_m and the ENU vector). The LS is elevation-weighted as
# RTKLIB's is. RTKLIB's moving-base solution of the same files, GPS L1 only: 193.085 deg,
# 0.055 deg (1σ) epoch to epoch (tests/data/real/README.md).
name: real_static_1m
seed: 1
duration_s: 300
sample_time_s: 1
gps:
  source: rinex
  rinex:
    base: ../tests/data/real/static_1m_2024-06-24/base.obs
    rover: ../tests/data/real/static_1m_2024-06-24/rover.obs
    nav: ../tests/data/real/static_1m_2024-06-24/base.nav
    clocks: separate
  platform: {type: ground, axis: vertical}
  antennas: {antenna1_m: [0, 0, 0], antenna2_m: [0.98885, 0, 0.0077], elevation_mask_deg: 10}
receiver:
  channels: 16
  software: {elevation_weighting: true}
raw_attitude: {source: gps}
estimators:
  - {name: simple_kin, type: simple_kinematic, process_noise_std_deg: 0.001,
     measurement_noise_std_deg: 0.07}
  - {name: multipath_kin, type: multipath_kinematic, process_noise_std_deg: 0.001,
     measurement_noise_std_deg: 0.05, a_mp: 0.98, b_mp_deg: 0.01}
  - {name: simple_dyn, type: simple_dynamical, process_noise_std_nm: 1.0e-6,
     measurement_noise_std_deg: 0.07}
  - {name: multipath_dyn, type: multipath_dynamical, process_noise_std_nm: 1.0e-6,
     measurement_noise_std_deg: 0.05, a_mp: 0.98, b_mp_deg: 0.01}
