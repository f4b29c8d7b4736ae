#include "models/reference_profile.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gpsatt {

ReferenceSample reference_at(const ReferenceParams& p, double t_s) {
  switch (p.kind) {
    case ReferenceParams::Kind::constant:
      return {p.value_rad, 0.0};
    case ReferenceParams::Kind::step:
      return {t_s >= p.time_s ? p.final_rad : p.value_rad, 0.0};
    case ReferenceParams::Kind::ramp: {
      const double slewing_s = std::clamp(t_s, p.start_s, p.stop_s) - p.start_s;
      const bool slewing = t_s >= p.start_s && t_s < p.stop_s;
      return {p.value_rad + p.rate_rad_s * slewing_s, slewing ? p.rate_rad_s : 0.0};
    }
    case ReferenceParams::Kind::sinusoid: {
      const double w = 2.0 * std::numbers::pi * p.frequency_hz;
      return {p.value_rad + p.amplitude_rad * std::sin(w * t_s + p.phase_rad),
              p.amplitude_rad * w * std::cos(w * t_s + p.phase_rad)};
    }
  }
  return {};
}

}  // namespace gpsatt
