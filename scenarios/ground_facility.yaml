# The paper's experimental set-up: the ESTEC GPS test facility (Noordwijk), a 1 m baseline on
# a tilt table held at a fixed attitude for 24 hours, the facility's reflectors (a wall 7.5 m
# to the east, the top edge of the parapet 2.2 m to the south below the antenna plane, a
# lightning rod beside the radome, the motor casing under the antenna support), 2.5 mm receiver noise, and a
# differential line bias of 12 mm removed by a one-hour self-survey at the known attitude.
# It reproduces the paper's Fig. 2 data: a differential-phase error of about 10.8 deg (1σ),
# of which the receiver noise is about 4.7 deg (2.5 mm), the rest multipath.
# The built-in constellation is used; for the real almanac in the project's shared data:
#   --set gps.constellation='{source: yuma, file: ../../shared/data/yuma_2020-01-01.alm}'
# (file names are relative to this file's folder).
name: ground_facility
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
