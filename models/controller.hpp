// PD attitude controller: u = −kp (θ_fb − θ_ref) − kd (ω_fb − ω_ref), optionally saturated.
#pragma once

#include "models/reference_profile.hpp"

namespace gpsatt {

struct PdControllerParams {
  double kp_nm_per_rad = 10.0;
  double kd_nms_per_rad = 226.0;
  double max_torque_nm = 0.0;  // 0: no saturation
};

// The controller's view of the attitude: whatever the feedback path delivers.
struct AttitudeFeedbackSample {
  double theta_rad = 0.0;
  double omega_rad_s = 0.0;
};

double pd_torque_nm(const PdControllerParams& params, const AttitudeFeedbackSample& feedback,
                    const ReferenceSample& reference);

}  // namespace gpsatt
