#include "models/raw_attitude_sensor.hpp"

namespace gpsatt {

RawAttitudeSensor::RawAttitudeSensor(const RawAttitudeSensorParams& params, StreamKey key)
    : params_(params),
      process_(params.multipath),
      multipath_stream_(key, "raw_attitude.multipath"),
      white_stream_(key, "raw_attitude.white_noise") {}

RawAttitudeSample RawAttitudeSensor::measure(double t_s, double truth_theta_rad,
                                             double& multipath_rad) {
  multipath_rad = started_ ? process_.step(multipath_stream_) : process_.start(multipath_stream_);
  started_ = true;
  if (params_.recorded) multipath_rad += params_.recorded->at(t_s);
  return {true,
          truth_theta_rad + multipath_rad + params_.white_noise_std_rad * white_stream_.normal()};
}

}  // namespace gpsatt
