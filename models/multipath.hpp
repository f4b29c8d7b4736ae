// Multipath generators, composable: each adds its part to the differential phase (and, the
// physical one, to the amplitudes) of every tracked satellite.
//
//  physical     specular reflection from finite planes and point scatterers fixed in the
//               site or the body frame (image method), per antenna and per satellite;
//  phase_ar1    the paper's first-order generator G_mp(z) = b / (z − a), one per satellite,
//               on the differential phase;
//  attitude_ar1 the same on the attitude: the phase error a rotation x_mp of the baseline
//               would cause, so the LS attitude error is x_mp;
//  recorded     an error stream from a CSV file (t_s, error_deg), on the attitude, played
//               with a time-scale factor (the paper reused ground data in orbit, × 14).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "models/random_streams.hpp"

namespace gpsatt {

enum class ReflectorFrame { site, body };

// A finite plane: the rectangle centre ± half_u·u ± half_v·v, with unit normal n = u × v
// pointing to the side that reflects.
struct PlaneReflector {
  ReflectorFrame frame = ReflectorFrame::site;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d axis_u = Eigen::Vector3d::UnitX();
  double half_u_m = 1.0;
  double half_v_m = 1.0;
  double coefficient = 0.1;                   // reflected amplitude over incident
  double phase_rad = 3.14159265358979323846;  // phase of the reflection
};

struct PointScatterer {
  ReflectorFrame frame = ReflectorFrame::site;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double coefficient = 0.05;
  double phase_rad = 0.0;
};

// One reflected ray at one antenna: extra path δ and arrival direction (unit, from the
// antenna towards where the ray comes from), or nothing.
struct ReflectedRay {
  bool exists = false;
  double extra_path_m = 0.0;
  Eigen::Vector3d arrival = Eigen::Vector3d::Zero();
};

// Image method: δ = 2 h (n·s), h = (p − q)·n the antenna's height over the plane, valid where
// the satellite is on the antenna's side and the specular point p + (h / n·s) s_r lies on the
// rectangle; s_r = s − 2 (s·n) n.
ReflectedRay plane_reflection(const PlaneReflector& plane, const Eigen::Vector3d& antenna,
                              const Eigen::Vector3d& line_of_sight);
// δ = |p − r| − (r − p)·s, arriving from r.
ReflectedRay point_scattering(const PointScatterer& point, const Eigen::Vector3d& antenna,
                              const Eigen::Vector3d& line_of_sight);

// What of a reflector's geometry does not depend on the line of sight, for antennas where they
// are: computed once where the antennas do not move in the reflector's frame (a body-frame
// reflector) and once an epoch otherwise, instead of for every satellite; both antennas' rays
// from a plane share its arrival direction. The functions above are these two steps.
struct PlaneAtAntennas {
  Eigen::Vector3d axis_v = Eigen::Vector3d::UnitY();  // n × u
  std::array<double, 2> height{};                     // (antenna − centre) · n
  std::array<double, 2> along_u{}, along_v{};         // (antenna − centre) · u, · v
};
PlaneAtAntennas plane_at_antennas(const PlaneReflector& plane, const Eigen::Vector3d& antenna_1,
                                  const Eigen::Vector3d& antenna_2);
std::array<ReflectedRay, 2> plane_reflections(const PlaneReflector& plane,
                                              const PlaneAtAntennas& at,
                                              const Eigen::Vector3d& line_of_sight);
struct PointAtAntenna {
  Eigen::Vector3d to_point = Eigen::Vector3d::Zero();  // p − r
  double distance = 0.0;                               // |p − r|; no ray where it is 0
  Eigen::Vector3d arrival = Eigen::Vector3d::Zero();   // (p − r) / |p − r|
};
PointAtAntenna point_at_antenna(const PointScatterer& point, const Eigen::Vector3d& antenna);
ReflectedRay point_scattering(const PointAtAntenna& at, const Eigen::Vector3d& line_of_sight);

// The composite of the direct signal and the reflections at each antenna, z_a = 1 + Σ α e^{jβ}:
// the differential phase error ψ1 − ψ2 = arg(z1 z̄2) (one arctangent in place of two; equal
// to arg z1 − arg z2 while |ψ1 − ψ2| < π, which holds whenever the coefficients sum below 1)
// and each antenna's power factor |z_a|² (what C/N0 moves by).
struct DifferentialComposite {
  double phase_error_rad = 0.0;
  std::array<double, 2> power_factor = {1.0, 1.0};
};
// Inline: it runs for every tracked satellite of every epoch.
inline DifferentialComposite differential_composite(std::complex<double> reflections_sum_1,
                                                    std::complex<double> reflections_sum_2) {
  const std::complex<double> z1 = 1.0 + reflections_sum_1, z2 = 1.0 + reflections_sum_2;
  const std::complex<double> product = z1 * std::conj(z2);
  // atan(y/x) where x > 0 (always, but for coefficients summing near 1): a third cheaper.
  return {product.real() > 0.0 ? std::atan(product.imag() / product.real())
                               : std::atan2(product.imag(), product.real()),
          {std::norm(z1), std::norm(z2)}};
}

struct Ar1Params {
  double a = 0.98;
  double b = 0.0;  // innovation scale: cycles (phase) or rad (attitude)
};

// x(k+1) = a x(k) + b e(k), e ~ N(0, 1): white noise through G_mp(z) = b / (z − a).
// start() draws x from the stationary distribution, σ = b / √(1 − a²).
class Ar1Process {
 public:
  explicit Ar1Process(const Ar1Params& p) : p_(p) {}
  double start(RandomStream& stream) {
    x_ = p_.b / std::sqrt(1.0 - p_.a * p_.a) * stream.normal();
    return x_;
  }
  double step(RandomStream& stream) {
    x_ = p_.a * x_ + p_.b * stream.normal();
    return x_;
  }
  double value() const { return x_; }

 private:
  Ar1Params p_;
  double x_ = 0.0;
};

struct RecordedStream {
  std::string path;
  std::vector<double> t_s;
  std::vector<double> error_rad;
  double time_scale = 1.0;
  bool wrap = true;
  double at(double t_s) const;
};

// Reads "t_s,error_deg" (a header line, then increasing times). Throws DataFileError.
RecordedStream read_recorded_stream(const std::string& path, double time_scale, bool wrap);
RecordedStream parse_recorded_stream(const std::string& text, const std::string& origin,
                                     double time_scale, bool wrap);

struct MultipathParams {
  std::vector<PlaneReflector> planes;
  std::vector<PointScatterer> points;
  std::vector<Ar1Params> phase_ar1;
  std::vector<Ar1Params> attitude_ar1;
  std::vector<RecordedStream> recorded;
};

}  // namespace gpsatt
