// The paper's four attitude estimators, fed the raw attitude (from the GPS LS solution or
// another source) at each epoch:
//   simple_kinematic     x(k+1) = x(k) + e_sat;                 y = x + e_meas
//   multipath_kinematic  x_sat random walk, x_mp(k+1) = a x_mp + b e_mp;  y = x_sat + x_mp + e_wn
//   simple_dynamical     (θ, ω) of J' θ̈ = u (+ torque noise), J' the assumed inertia; y = θ + e
//   multipath_dynamical  the same, augmented with x_mp;         y = θ + x_mp + e_wn
// The dynamical filters use the commanded torque, which the flight software knows.
#pragma once

#include <string>
#include <variant>

#include "estimators/enum_names.hpp"
#include "estimators/kalman_filter.hpp"

namespace gpsatt {

enum class FilterType {
  simple_kinematic,
  multipath_kinematic,
  simple_dynamical,
  multipath_dynamical
};

constexpr bool is_dynamical(FilterType t) {
  return t == FilterType::simple_dynamical || t == FilterType::multipath_dynamical;
}
constexpr bool is_multipath(FilterType t) {
  return t == FilterType::multipath_kinematic || t == FilterType::multipath_dynamical;
}
inline constexpr std::array<EnumName<FilterType>, 4> kFilterTypeNames = {
    {{FilterType::simple_kinematic, "simple_kinematic"},
     {FilterType::multipath_kinematic, "multipath_kinematic"},
     {FilterType::simple_dynamical, "simple_dynamical"},
     {FilterType::multipath_dynamical, "multipath_dynamical"}}};
constexpr const char* to_string(FilterType t) { return name_of(kFilterTypeNames, t); }

// The defaults, in the units a scenario gives them, once: the scenario's key table (and so the
// loader and the reference) and the struct below all take them from here.
struct AttitudeFilterDefaults {
  static constexpr double process_noise_std_deg = 0.01;  // kinematic, per sample
  static constexpr double process_noise_std_nm = 1e-3;   // dynamical
  static constexpr double a_mp = 0.98;
  static constexpr double b_mp_deg = 0.0345;
  // simple: the whole raw error; multipath: its white part
  static constexpr double measurement_noise_std_deg(FilterType t) {
    return is_multipath(t) ? 0.10 : 0.20;
  }
};

inline constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;

struct AttitudeFilterConfig {
  std::string name;
  FilterType type = FilterType::simple_kinematic;
  // kinematic: random-walk step of θ per sample (1σ)
  double process_noise_std_rad = AttitudeFilterDefaults::process_noise_std_deg * kRadPerDeg;
  // dynamical: white torque held over each sample (1σ)
  double process_noise_std_nm = AttitudeFilterDefaults::process_noise_std_nm;
  // simple: the whole raw error; multipath: its white part (the default is the simple one's)
  double measurement_noise_std_rad =
      AttitudeFilterDefaults::measurement_noise_std_deg(FilterType::simple_kinematic) * kRadPerDeg;
  double a_mp = AttitudeFilterDefaults::a_mp;
  double b_mp_rad = AttitudeFilterDefaults::b_mp_deg * kRadPerDeg;
  double inertia_kgm2 = 200.0;   // the filter's (assumed) inertia
  bool steady_state = false;     // the Riccati steady-state gain instead of P(k)
  double gate_sigma = 0.0;       // reject innovations beyond gate·√S (0: no gate)
  double paper_sigma_deg = 0.0;  // the paper's figure, for the printed table (0: none)

  // The tunable process noise: rad per sample (kinematic) or N m (dynamical).
  double& process_noise() {
    return is_dynamical(type) ? process_noise_std_nm : process_noise_std_rad;
  }
  double process_noise() const {
    return is_dynamical(type) ? process_noise_std_nm : process_noise_std_rad;
  }
};

struct FilterEstimate {
  bool valid = false;  // initialised by a first measurement
  double theta_rad = 0.0;
  double theta_std_rad = 0.0;  // the filter's own posterior σ of θ
  bool has_rate = false;
  double omega_rad_s = 0.0;
  double innovation_rad = 0.0;
  double innovation_std_rad = 0.0;
  bool updated = false;   // this epoch's measurement was used
  bool rejected = false;  // it failed the gate
};

// The parameters that set a filter's gain, for messages: "process noise 1e-07 deg, ...".
std::string describe_parameters(const AttitudeFilterConfig& c);

class AttitudeFilter {
 public:
  // Builds the model; with steady_state, solves the Riccati equation once, or throws
  // RiccatiError naming the filter and its parameters.
  AttitudeFilter(const AttitudeFilterConfig& config, double sample_time_s);

  // One epoch: propagate over the last interval with the torque commanded for it (not at the
  // first epoch), then update with the raw attitude if there is one.
  const FilterEstimate& step(bool have_measurement, double raw_theta_rad, double torque_nm);

  const AttitudeFilterConfig& config() const { return config_; }
  // The steady-state gain of the Riccati solution (for tests); zero unless steady_state.
  Eigen::VectorXd steady_state_gain() const;

 private:
  template <int N>
  void step_filter(LinearKalmanFilter<N>& f, bool have, double y, double torque_nm);
  template <int N>
  void build();

  AttitudeFilterConfig config_;
  double sample_time_s_;
  bool started_ = false;
  std::variant<std::monostate, LinearKalmanFilter<1>, LinearKalmanFilter<2>, LinearKalmanFilter<3>>
      filter_;
  FilterEstimate estimate_;
};

}  // namespace gpsatt
