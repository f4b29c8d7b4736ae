# The SNR technique in the LEO closed loop: leo_filters.yaml (the solar panel and the boom of
# the leo_spacecraft preset, 2.5 mm noise, the four filters on the raw LS attitude) with the
# receiver software's automatic SNR compensation before the LS attitude. Compare with
#   gpsatt run scenarios/snr_leo.yaml --set receiver.software.snr.enabled=false
# (the filters keep the generator identified without compensation).
name: snr_leo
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
    # Fringes turn about 14 times faster in orbit than on the ground: a wider differentiator,
    # a shorter regression (measured on 6 h: 25 % of the multipath removed, against 5 % worse
    # with the ground's settings).
    # The per-satellite regression: the joint one (the default) removes less (23.2 % against
    # 24.5 %) and leaves a larger LS attitude error (0.188 deg against 0.182;
    # results/studies.md, SNR compensation).
    # With `method: reflector_model` (--set receiver.software.snr.method=reflector_model):
    # shorter samples and windows for the same reason (measured on 6 h: 63 % removed with
    # these, 62 % at 2 s samples).
    snr: {enabled: true, jerk_psd: 2e-5, regression_samples: 300, smoothing_s: 5,
          regression: per_satellite,
          reflector: {decimation_s: 5, window_s: 7200, refit_interval_s: 3600,
                      gate_time_constant_s: 300}}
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
