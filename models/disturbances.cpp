#include "models/disturbances.hpp"

#include <string>

namespace gpsatt {

HeldDisturbances::HeldDisturbances(const DisturbanceParams& params, StreamKey key,
                                   double sample_time_s)
    : step_scale_(std::sqrt(sample_time_s)) {
  for (const double c : params.constants_nm) constant_nm_ += c;
  for (std::size_t i = 0; i < params.random_walks.size(); ++i) {
    walk_nm_.push_back(params.random_walks[i].initial_nm);
    walk_std_.push_back(params.random_walks[i].std_nm_per_sqrt_s);
    walk_streams_.emplace_back(key, "disturbance.random_walk." + std::to_string(i));
  }
}

double HeldDisturbances::next_interval_nm() {
  double held = constant_nm_;
  for (std::size_t i = 0; i < walk_nm_.size(); ++i) {
    held += walk_nm_[i];
    walk_nm_[i] += walk_std_[i] * step_scale_ * walk_streams_[i].normal();
  }
  return held;
}

}  // namespace gpsatt
