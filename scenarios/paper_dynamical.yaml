# The paper's dynamical comparison (Table: raw 0.20, simple KF 0.12, multipath KF 0.09 deg):
# as paper_kinematic.yaml, with the dynamical filters: state (θ, ω) of J' θ̈ = u with the
# commanded torque known and an inertia 10 % off the truth (J' = 220 kg m²), the multipath
# one augmented with x_mp.
# Tuning, the "paper" protocol: one torque process noise for both, chosen (bisection over
# 24 h, seed 1) so that the simple filter meets the paper's 0.12 deg: 1.828e-5 N m (1σ, held
# over each sample).
name: paper_dynamical
seed: 1
duration_s: 86400
raw_attitude: {source: statistical, a_mp: 0.98, b_mp_deg: 0.0345, white_noise_std_deg: 0.10}
estimators:
  - {name: simple_kf, type: simple_dynamical, process_noise_std_nm: 1.828e-5,
     inertia_error_percent: 10, measurement_noise_std_deg: 0.20, paper_sigma_deg: 0.12}
  - {name: multipath_kf, type: multipath_dynamical, process_noise_std_nm: 1.828e-5,
     inertia_error_percent: 10, measurement_noise_std_deg: 0.10, a_mp: 0.98, b_mp_deg: 0.0345,
     paper_sigma_deg: 0.09}
