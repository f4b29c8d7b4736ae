# The SNR technique on the paper's test facility (ground_facility.yaml): several reflectors
# (the wall, the parapet's edge, the motor casing, the lightning rod), where the single
# dominant reflector behind dΔA/dt = −A ω_mp Δφ_mp holds only part of the time. The receiver
# software's automatic algorithm labels each satellite's spans R1 (proportional), R2
# (proportional plus an offset) or R3 (no relation) from its own LS residuals and compensates
# in R1 and R2. The paper saw R1 about 20-30 % of the time; Comp & Axelrad (IEEE TAES 1998)
# removed about 47 % of differential carrier-phase multipath with SNR-based corrections.
#   gpsatt run scenarios/snr_facility.yaml        summary.json: snr.regions.*.share, reduction
#   gpsatt report results/snr_facility            Fig. 17 and before/after per satellite
name: snr_facility
seed: 1
duration_s: 86400
controller:
  reference: {type: constant, value_deg: 0}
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
    # The per-satellite regression: with several reflections at once the joint one (the
    # default) removes more of the multipath (16 % against 8 %) but its corrections pull the
    # LS attitude (0.177 deg against 0.170, and 0.172 without SNR; results/studies.md).
    snr: {enabled: true, scaling: automatic, derivative: kalman, regression: per_satellite}
output:
  observations: true
