# A 10-degree slew at 0.1 deg/s from t = 60 s, with the paper's feedback noise and
# disturbance, and a reaction-wheel-like torque limit of 0.05 N m.
name: slew
seed: 1
duration_s: 600
controller:
  max_torque_nm: 0.05
  reference: {type: ramp, initial_deg: 0, rate_dps: 0.1, start_s: 60, stop_s: 160}
