// Flight software: the attitude and rate that the controller is fed, from the sensor record.
//
// The rate comes either from the sensor's rate gyro, or, for an angle-only sensor, from the
// backward difference of consecutive angles (ω(k) = (θ(k) − θ(k−1)) / T, 0 at the first epoch).
// Later estimators (the Kalman filters) plug in here as other feedback sources.
#pragma once

#include "estimators/enum_names.hpp"
#include "models/measurement_record.hpp"

namespace gpsatt {

struct AttitudeEstimate {
  double theta_rad = 0.0;
  double omega_rad_s = 0.0;
};

enum class RateSource { sensor, finite_difference };
// The scenario's names: the gyro is the rate sensor.
inline constexpr std::array<EnumName<RateSource>, 2> kRateSourceNames = {
    {{RateSource::sensor, "gyro"}, {RateSource::finite_difference, "finite_difference"}}};

class AttitudeFeedback {
 public:
  AttitudeFeedback(RateSource rate_source, double sample_time_s);
  AttitudeEstimate update(const MeasurementRecord& record);

 private:
  RateSource rate_source_;
  double sample_time_s_;
  bool have_previous_ = false;
  double previous_theta_rad_ = 0.0;
};

}  // namespace gpsatt
