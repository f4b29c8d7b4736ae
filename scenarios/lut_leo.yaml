# The look-up table in orbit (the paper's closing remark: one table per spacecraft, built in
# orbit): the LEO closed loop of leo_filters.yaml (solar panel and boom multipath, 2.5 mm
# noise, the four filters on the raw LS attitude). A commissioning day at the commanded
# nadir-pointing attitude, which the software takes as known (the controller holds it within
# about 0.02 deg), builds the table for the spacecraft's own reflectors; the next day, with
# its own seed, runs the closed loop with the table in the receiver software (directions from
# the LS estimate, iterated where the bound allows).
#   gpsatt lut study scenarios/lut_leo.yaml
# compares, on the apply day, the differential-phase error, and in the folders apply_none/
# and apply/ the LS attitude error (metrics.raw) and the four filters' errors without and
# with the table.
name: lut_leo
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
  software:
    attitude_known: true   # during the commissioning survey: the commanded attitude
    lut: {interpolation: bilinear, lookup: estimate, iterate: true}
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
lut:
  survey_days: 1
  apply_day: 2
  cell_deg: 1
  min_samples: 10
  fir: {cutoff_hz: 0.01, order: 600, window: hamming}
output: {observations: false}
