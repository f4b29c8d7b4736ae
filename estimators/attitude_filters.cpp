#include "estimators/attitude_filters.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace gpsatt {
namespace {

// Torque held over one sample T on J θ̈ = u: Δθ = T²/2J u, Δω = T/J u.
Eigen::Vector2d torque_input(double T, double J) { return {T * T / (2.0 * J), T / J}; }

}  // namespace

AttitudeFilter::AttitudeFilter(const AttitudeFilterConfig& config, double sample_time_s)
    : config_(config), sample_time_s_(sample_time_s) {
  try {
    switch (config_.type) {
      case FilterType::simple_kinematic:
        build<1>();
        break;
      case FilterType::multipath_kinematic:
      case FilterType::simple_dynamical:
        build<2>();
        break;
      case FilterType::multipath_dynamical:
        build<3>();
        break;
    }
  } catch (const RiccatiError& e) {
    throw RiccatiError("estimator '" + config_.name + "' (" + to_string(config_.type) +
                       ", steady_state) has no steady-state gain for its parameters (" +
                       describe_parameters(config_) + "): " + e.what());
  }
}

std::string describe_parameters(const AttitudeFilterConfig& c) {
  constexpr double kToDeg = 180.0 / 3.14159265358979323846;
  char text[256];
  if (is_dynamical(c.type)) {
    std::snprintf(text, sizeof text, "process noise %.6g N m, inertia %.6g kg m2",
                  c.process_noise_std_nm, c.inertia_kgm2);
  } else {
    std::snprintf(text, sizeof text, "process noise %.6g deg", c.process_noise_std_rad * kToDeg);
  }
  std::string s = text;
  std::snprintf(text, sizeof text, ", measurement noise %.6g deg",
                c.measurement_noise_std_rad * kToDeg);
  s += text;
  if (is_multipath(c.type)) {
    std::snprintf(text, sizeof text, ", a_mp %.9g, b_mp %.6g deg", c.a_mp, c.b_mp_rad * kToDeg);
    s += text;
  }
  return s;
}

template <int N>
void AttitudeFilter::build() {
  using KF = LinearKalmanFilter<N>;
  const double T = sample_time_s_;
  const double r = config_.measurement_noise_std_rad * config_.measurement_noise_std_rad;
  const double mp_var = config_.b_mp_rad * config_.b_mp_rad / (1.0 - config_.a_mp * config_.a_mp);
  typename KF::Model m;
  typename KF::Vector x0 = KF::Vector::Zero();
  typename KF::Matrix p0 = KF::Matrix::Zero();
  m.R = r;
  const Eigen::Vector2d g = torque_input(T, config_.inertia_kgm2);
  const double q_kin = config_.process_noise_std_rad * config_.process_noise_std_rad;
  const double q_torque = config_.process_noise_std_nm * config_.process_noise_std_nm;
  if constexpr (N == 1) {  // simple kinematic
    m.Q(0, 0) = q_kin;
    m.H(0, 0) = 1.0;
    p0(0, 0) = r;
  } else if constexpr (N == 2) {
    if (config_.type == FilterType::multipath_kinematic) {
      m.F(1, 1) = config_.a_mp;
      m.Q(0, 0) = q_kin;
      m.Q(1, 1) = config_.b_mp_rad * config_.b_mp_rad;
      m.H << 1.0, 1.0;
      p0(0, 0) = r + mp_var;
      p0(1, 1) = mp_var;
    } else {  // simple dynamical
      m.F(0, 1) = T;
      m.G = g;
      m.Q = g * g.transpose() * q_torque;
      m.H << 1.0, 0.0;
      p0(0, 0) = r;
      p0(1, 1) = 1e-6;  // (0.057 deg/s)² a priori on the rate
    }
  } else {  // multipath dynamical
    m.F(0, 1) = T;
    m.F(2, 2) = config_.a_mp;
    m.G << g(0), g(1), 0.0;
    m.Q.template topLeftCorner<2, 2>() = g * g.transpose() * q_torque;
    m.Q(2, 2) = config_.b_mp_rad * config_.b_mp_rad;
    m.H << 1.0, 0.0, 1.0;
    p0(0, 0) = r + mp_var;
    p0(1, 1) = 1e-6;
    p0(2, 2) = mp_var;
  }
  filter_.template emplace<KF>(m, x0, p0, config_.steady_state);
}

template <int N>
void AttitudeFilter::step_filter(LinearKalmanFilter<N>& f, bool have, double y, double torque_nm) {
  f.predict(torque_nm);
  estimate_.updated = false;
  estimate_.rejected = false;
  // No measurement, no innovation: the outputs leave its columns empty.
  estimate_.innovation_rad = 0.0;
  estimate_.innovation_std_rad = 0.0;
  if (have) {
    estimate_.updated = f.update(y, config_.gate_sigma);
    estimate_.rejected = !estimate_.updated;
    estimate_.innovation_rad = f.innovation();
    estimate_.innovation_std_rad = std::sqrt(f.innovation_variance());
  }
  estimate_.theta_rad = f.state()(0);
  estimate_.theta_std_rad = std::sqrt(std::max(f.covariance()(0, 0), 0.0));
  if constexpr (N >= 2) {
    const bool dynamical = is_dynamical(config_.type);
    estimate_.has_rate = dynamical;
    estimate_.omega_rad_s = dynamical ? f.state()(1) : 0.0;
  }
}

const FilterEstimate& AttitudeFilter::step(bool have, double y, double torque_nm) {
  if (!started_) {
    if (!have) return estimate_;
    std::visit(
        [&](auto& f) {
          if constexpr (!std::is_same_v<std::decay_t<decltype(f)>, std::monostate>) {
            auto x0 = f.state();
            x0.setZero();
            x0(0) = y;
            f.set_state(x0);
          }
        },
        filter_);
    started_ = true;
    estimate_.valid = true;
    estimate_.theta_rad = y;
    estimate_.has_rate = is_dynamical(config_.type);
    estimate_.updated = true;
    return estimate_;
  }
  // Kinematic filters take no input: their G is zero.
  std::visit(
      [&](auto& f) {
        if constexpr (!std::is_same_v<std::decay_t<decltype(f)>, std::monostate>) {
          step_filter(f, have, y, torque_nm);
        }
      },
      filter_);
  return estimate_;
}

Eigen::VectorXd AttitudeFilter::steady_state_gain() const {
  Eigen::VectorXd gain;
  std::visit(
      [&](const auto& f) {
        if constexpr (!std::is_same_v<std::decay_t<decltype(f)>, std::monostate>) {
          gain = f.steady_state_gain();
        }
      },
      filter_);
  return gain;
}

}  // namespace gpsatt
