# The paper's single-axis satellite (Pasetti & Giulicchi, "satellite model"): J = 200 kg m²,
# PD control kp = 10 N m/rad, kd = 226 N m s/rad, attitude feedback = truth + 0.1 deg white
# noise (1σ), sinusoidal disturbance 0.01 N m at 0.05 Hz, sampled at 1 s, for 24 hours.
# It is the default scenario of the README's first command.
name: paper_closed_loop
seed: 1
duration_s: 86400
sample_time_s: 1.0
spacecraft:
  inertia_kgm2: 200
controller:
  kp_nm_per_rad: 10
  kd_nms_per_rad: 226
  reference: {type: constant, value_deg: 0}
  feedback: {source: truth, noise_std_deg: 0.1, rate_source: gyro}
disturbances:
  - {type: sinusoid, amplitude_nm: 0.01, frequency_hz: 0.05, phase_deg: 0}
integrator: {method: adams}
