// The attitude sensor behind the controller's feedback: truth plus white noise
// (the paper: 0.1 deg, 1σ), and optionally a rate gyro (truth rate plus white noise).
#pragma once

#include "models/measurement_record.hpp"
#include "models/random_streams.hpp"
#include "models/rigid_body.hpp"

namespace gpsatt {

struct AttitudeSensorParams {
  double noise_std_rad = 0.1 * 3.14159265358979323846 / 180.0;
  bool has_rate = true;
  double rate_noise_std_rad_s = 0.0;
};

class AttitudeSensor {
 public:
  AttitudeSensor(const AttitudeSensorParams& params, StreamKey key);
  AttitudeSensorSample measure(const SingleAxisState& truth);

 private:
  AttitudeSensorParams params_;
  RandomStream angle_noise_;
  RandomStream rate_noise_;
};

}  // namespace gpsatt
