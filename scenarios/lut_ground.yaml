# The paper's multipath bias compensation on the ESTEC test facility (its "Multipath bias
# compensation" section, Fig. 7 and the error budget): the baseline on the tilt table at a
# fixed, known attitude among the facility's reflectors (as ground_facility.yaml). The
# software knows the attitude (attitude_known), so during the survey it tabulates each
# satellite's residual against it, low-passed by a zero-phase FIR (cut-off 0.01 Hz), per 1 × 1
# deg cell of the direction of arrival in the antenna frame.
#   gpsatt lut study scenarios/lut_ground.yaml    build from days 1-4, apply on day 5 (its own
#                                                 seed; the constellation repeats a sidereal
#                                                 day, about 236 s earlier each day), the grid
#                                                 study 1, 2, 4 deg and none, the error budget
#   gpsatt lut build scenarios/lut_ground.yaml    the tables alone
#   gpsatt lut apply TABLE scenarios/lut_ground.yaml   day 5 with a table, a run's outputs
# The paper: 10.8 → 6.1 deg (1σ) with 1 deg cells, the grid study 5.06 / 6.09 / 7.13 / 9.99
# deg for one satellite, the budget 10.8 / 6.1 / 3.1 / 4.4 / 5.4 deg. Measured (seed 1):
# 10.9 → 5.36 deg; PRN 11 5.02 / 5.48 / 6.85 / 11.6; budget 10.9 / 5.36 / 3.45 / 0.48 / 3.48.
name: lut_ground
seed: 1
duration_s: 86400
controller:
  reference: {type: constant, value_deg: 0}   # the table's commanded angle
gps:
  start: {date: "2020-01-01T00:00:00"}
  constellation: {source: builtin}
  platform: {type: ground, attitude: reference, table_height_m: 1.3}
  antennas: {line_bias_mm: 12}
multipath:
  - {type: preset, name: estec_facility}
receiver:
  phase_noise_std_mm: 2.5
  software:
    line_bias: {mode: self_survey, survey_duration_s: 3600, survey_attitude_deg: 0}
    attitude_known: true
    lut: {interpolation: bilinear, lookup: estimate, iterate: true, max_iterations: 10}
lut:
  survey_days: 4
  apply_day: 5
  cell_deg: 1
  min_samples: 10
  fir: {cutoff_hz: 0.01, order: 600, window: hamming}
  budget_average_s: 4
