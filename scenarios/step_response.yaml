# A 1-degree reference step at t = 10 s with no noise and no disturbance: the sampled loop's
# step response (the foundation's analytic check, tests/sim/test_closed_loop_truth.cpp).
# With kd T / J = 1.13 the loop has one real pole at -0.11, so θ alternates slightly around
# its slow approach (pole 0.955, time constant about 22 s).
name: step_response
seed: 1
duration_s: 300
controller:
  reference: {type: step, initial_deg: 0, final_deg: 1, time_s: 10}
  feedback: {noise_std_deg: 0}
disturbances: []
