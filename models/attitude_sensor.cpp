#include "models/attitude_sensor.hpp"

namespace gpsatt {

AttitudeSensor::AttitudeSensor(const AttitudeSensorParams& params, StreamKey key)
    : params_(params),
      angle_noise_(key, "feedback.attitude_noise"),
      rate_noise_(key, "feedback.rate_noise") {}

AttitudeSensorSample AttitudeSensor::measure(const SingleAxisState& truth) {
  AttitudeSensorSample sample;
  sample.theta_rad = truth.theta_rad + params_.noise_std_rad * angle_noise_.normal();
  sample.has_rate = params_.has_rate;
  if (params_.has_rate) {
    // The rate stream is its own: skipping its draws when it is silent changes no other.
    sample.omega_rad_s = truth.omega_rad_s;
    if (params_.rate_noise_std_rad_s > 0.0) {
      sample.omega_rad_s += params_.rate_noise_std_rad_s * rate_noise_.normal();
    }
  }
  return sample;
}

}  // namespace gpsatt
