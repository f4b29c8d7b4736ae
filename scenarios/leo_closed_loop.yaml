# The paper's single-axis satellite in a sun-synchronous 800 km orbit, nadir pointing, its
# body turned by θ about the orbit normal by the closed loop (J = 200 kg m², PD control,
# 0.01 N m disturbance at 0.05 Hz); two antennas 1 m apart on the zenith face; multipath from
# a solar panel beside the antennas and a boom; 2.5 mm receiver noise; the Earth blocks what
# is below the limb (plus 100 km). It reproduces the paper's raw LS attitude error of about
# 0.20 deg (1σ) over 24 hours.
name: leo_closed_loop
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
output: {observations: false}
