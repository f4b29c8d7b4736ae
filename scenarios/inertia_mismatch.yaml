# The paper's inertia-mismatch claim: the multipath filter's relative gain over the simple one
# is unchanged or greater as the filters' assumed inertia J' departs from the truth's 200 kg m².
# paper_dynamical.yaml (24 h, statistical raw attitude a_mp 0.98, b_mp 0.0345 deg, white
# 0.10 deg) swept over the assumed inertia error of both dynamical filters from −50 % to
# +50 %, under two tunings held over the sweep: the paper's (one torque process noise for both,
# 1.828e-5 N m, set so the simple filter meets 0.12 deg at +10 %) and best-each (each filter's
# own best against the truth at +10 %, `gpsatt tune scenarios/paper_dynamical.yaml --protocol
# best_each`: 1e-8 N m for both, the bottom of its search range).
#   gpsatt sweep scenarios/inertia_mismatch.yaml --runs 20     sweep.csv, sweep_*.png
# Each point is a campaign of the same runs (the same master seed): the points differ by the
# swept keys alone. `gpsatt run` on this file runs the paper's point (+10 %, paper tuning).
name: inertia_mismatch
seed: 1
duration_s: 86400
integrator: {method: exact}
raw_attitude: {source: statistical, a_mp: 0.98, b_mp_deg: 0.0345, white_noise_std_deg: 0.10}
estimators:
  - {name: simple_kf, type: simple_dynamical, process_noise_std_nm: 1.828e-5,
     inertia_error_percent: 10, measurement_noise_std_deg: 0.20, paper_sigma_deg: 0.12}
  - {name: multipath_kf, type: multipath_dynamical, process_noise_std_nm: 1.828e-5,
     inertia_error_percent: 10, measurement_noise_std_deg: 0.10, a_mp: 0.98, b_mp_deg: 0.0345,
     paper_sigma_deg: 0.09}
output: {timeseries: false}
sweep:
  - name: inertia_error_percent
    keys: [estimators.0.inertia_error_percent, estimators.1.inertia_error_percent]
    values: {from: -50, to: 50, count: 11}
  - name: tuning
    keys: [estimators.0.process_noise_std_nm, estimators.1.process_noise_std_nm]
    values: [[1.828e-5, 1.828e-5], [1e-8, 1e-8]]
    labels: [paper, best_each]
  - name: gain
    keys: [estimators.0.steady_state, estimators.1.steady_state]
    values: [[false, false], [true, true]]
    labels: [time_varying, steady_state]
