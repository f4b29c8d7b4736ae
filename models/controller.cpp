#include "models/controller.hpp"

#include <algorithm>

namespace gpsatt {

double pd_torque_nm(const PdControllerParams& p, const AttitudeFeedbackSample& feedback,
                    const ReferenceSample& reference) {
  const double u = -p.kp_nm_per_rad * (feedback.theta_rad - reference.theta_rad) -
                   p.kd_nms_per_rad * (feedback.omega_rad_s - reference.omega_rad_s);
  if (p.max_torque_nm > 0.0) return std::clamp(u, -p.max_torque_nm, p.max_torque_nm);
  return u;
}

}  // namespace gpsatt
