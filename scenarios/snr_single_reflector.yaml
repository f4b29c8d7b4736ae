# The SNR technique where it should shine: one dominant reflector, the ground 1.3 m below the
# antennas (a large plane, coefficient 0.4 before the antenna's gain towards the ray), the
# table held at 20 deg so that the two antennas stand at different heights over it (a level
# baseline would see the same reflection at both, and no differential error). For one
# reflection dΔA/dt = −A ω_mp Δφ_mp, with A the direct amplitude and ω_mp the reflection's
# fringe rate: the receiver software estimates the derivative causally (a Kalman
# differentiator on the differential amplitude from both antennas' C/N0), labels each
# satellite's spans R1 (proportional), R2 (proportional plus an offset) or R3 over the last
# 900 s, and compensates in R1 and R2 with the joint regression of all satellites' LS
# residuals on their derivatives (the default; 61 % of the multipath removed over 24 h).
#   gpsatt run scenarios/snr_single_reflector.yaml      summary.json: metrics.multipath_phase,
#                                                       metrics.multipath_phase_snr, snr.*
#   gpsatt report results/snr_single_reflector          Fig. 17 and before/after per satellite
name: snr_single_reflector
seed: 1
duration_s: 86400
controller:
  reference: {type: constant, value_deg: 20}
gps:
  start: {date: "2020-01-01T00:00:00"}
  constellation: {source: builtin}
  platform: {type: ground, attitude: reference, table_height_m: 1.3}
  antennas: {line_bias_mm: 12}
multipath:
  - {type: plane, frame: site, center_m: [0, 0, 0], normal: [0, 0, 1], axis_u: [1, 0, 0],
     half_u_m: 500, half_v_m: 500, coefficient: 0.4, phase_deg: 180}
receiver:
  phase_noise_std_mm: 2.5
  software:
    line_bias: {mode: self_survey, survey_duration_s: 3600, survey_attitude_deg: 20}
    snr: {enabled: true, scaling: automatic, derivative: kalman}
output:
  observations: true
