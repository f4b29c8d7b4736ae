// Attitude reference profiles for the controller: constant, step, ramp (slew), sinusoid.
#pragma once

namespace gpsatt {

struct ReferenceParams {
  enum class Kind { constant, step, ramp, sinusoid };
  Kind kind = Kind::constant;
  double value_rad = 0.0;      // constant; step: value before the step; ramp: start value
  double final_rad = 0.0;      // step: value after the step
  double time_s = 0.0;         // step: when it steps
  double rate_rad_s = 0.0;     // ramp: slew rate
  double start_s = 0.0;        // ramp: start of the slew
  double stop_s = 0.0;         // ramp: end of the slew (holds after)
  double amplitude_rad = 0.0;  // sinusoid
  double frequency_hz = 0.0;   // sinusoid
  double phase_rad = 0.0;      // sinusoid
};

struct ReferenceSample {
  double theta_rad = 0.0;
  double omega_rad_s = 0.0;
};

ReferenceSample reference_at(const ReferenceParams& params, double t_s);

}  // namespace gpsatt
