#include "estimators/attitude_feedback.hpp"

namespace gpsatt {

AttitudeFeedback::AttitudeFeedback(RateSource rate_source, double sample_time_s)
    : rate_source_(rate_source), sample_time_s_(sample_time_s) {}

AttitudeEstimate AttitudeFeedback::update(const MeasurementRecord& record) {
  AttitudeEstimate estimate;
  estimate.theta_rad = record.attitude.theta_rad;
  if (rate_source_ == RateSource::sensor) {
    estimate.omega_rad_s = record.attitude.omega_rad_s;
  } else if (have_previous_) {
    estimate.omega_rad_s = (record.attitude.theta_rad - previous_theta_rad_) / sample_time_s_;
  }
  previous_theta_rad_ = record.attitude.theta_rad;
  have_previous_ = true;
  return estimate;
}

}  // namespace gpsatt
