# The paper's kinematic comparison (Table: raw 0.20, simple KF 0.16, multipath KF 0.10 deg):
# the single-axis satellite of the paper in its closed loop, the raw attitude from the
# statistical attitude-level source (truth + first-order multipath + white noise), and the
# simple and the multipath kinematic Kalman filters fed the same raw attitude.
#
# Split of the raw 0.20 deg (1σ): white 0.10 deg, coloured 0.173 deg with a_mp = 0.98
# (b_mp = 0.0345 deg; the paper's fitted b_mp = 0.044 deg alone would give 0.22 deg).
# Tuning, the "paper" protocol: one process noise for both filters, chosen (bisection over
# 24 h, seed 1) so that the simple filter meets the paper's 0.16 deg: 0.01501 deg per step.
# The multipath filter's figure is then a prediction. It knows a_mp and b_mp exactly here.
name: paper_kinematic
seed: 1
duration_s: 86400
raw_attitude: {source: statistical, a_mp: 0.98, b_mp_deg: 0.0345, white_noise_std_deg: 0.10}
estimators:
  - {name: simple_kf, type: simple_kinematic, process_noise_std_deg: 0.01501,
     measurement_noise_std_deg: 0.20, paper_sigma_deg: 0.16}
  - {name: multipath_kf, type: multipath_kinematic, process_noise_std_deg: 0.01501,
     measurement_noise_std_deg: 0.10, a_mp: 0.98, b_mp_deg: 0.0345, paper_sigma_deg: 0.10}
