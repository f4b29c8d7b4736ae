// Disturbance torques: a composable list of sinusoids, constants and random walks.
#pragma once

#include <cmath>
#include <vector>

#include "models/random_streams.hpp"

namespace gpsatt {

// d(t) = amplitude · sin(2π f t + phase), continuous in time (not held).
struct SinusoidalTorque {
  double amplitude_nm = 0.01;
  double angular_frequency_rad_s = 2.0 * 3.14159265358979323846 * 0.05;
  double phase_rad = 0.0;
  double at(double t_s) const {
    return amplitude_nm * std::sin(angular_frequency_rad_s * t_s + phase_rad);
  }
};

// A torque random walk, held constant over each sample interval:
// d(k+1) = d(k) + σ √T n(k), n ~ N(0, 1).
struct RandomWalkTorqueParams {
  double initial_nm = 0.0;
  double std_nm_per_sqrt_s = 0.0;
};

struct DisturbanceParams {
  std::vector<SinusoidalTorque> sinusoids;
  std::vector<double> constants_nm;
  std::vector<RandomWalkTorqueParams> random_walks;
};

// The held (piecewise-constant) part of the disturbances; the sinusoids are evaluated by the
// plant inside the interval.
class HeldDisturbances {
 public:
  HeldDisturbances(const DisturbanceParams& params, StreamKey key, double sample_time_s);

  // Torque held over the interval that starts now; advances the random walks for the next one.
  double next_interval_nm();

 private:
  double constant_nm_ = 0.0;
  double step_scale_ = 0.0;
  std::vector<double> walk_nm_;
  std::vector<double> walk_std_;
  std::vector<RandomStream> walk_streams_;
};

}  // namespace gpsatt
