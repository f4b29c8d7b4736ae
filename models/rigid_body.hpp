// Single-axis rigid body: J θ̈ = u + d(t).
#pragma once

#include <vector>

#include "models/disturbances.hpp"

namespace gpsatt {

struct SingleAxisState {
  double theta_rad = 0.0;
  double omega_rad_s = 0.0;
};

struct SingleAxisPlant {
  double inertia_kgm2 = 200.0;
  // The torques that vary inside a sample interval; everything else (control torque, constant
  // and random-walk disturbances) is held over the interval and passed as `held_torque_nm`.
  std::vector<SinusoidalTorque> sinusoidal_torques;

  double continuous_torque_nm(double t_s) const {
    double sum = 0.0;
    for (const auto& s : sinusoidal_torques) sum += s.at(t_s);
    return sum;
  }

  // ẋ = f(t, x): x = (θ, ω).
  void derivative(double t_s, double held_torque_nm, const double* x, double* xdot) const {
    xdot[0] = x[1];
    xdot[1] = (held_torque_nm + continuous_torque_nm(t_s)) / inertia_kgm2;
  }
};

}  // namespace gpsatt
