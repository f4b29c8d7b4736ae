#include "estimators/gps_attitude.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace gpsatt {
namespace {

// pred(θ) = A cos θ + B sin θ + C: the phase b(θ)·s/λ for one line of sight, with the mount
// folded in (b_ref(θ) = R_z(h)ᵀ R_y(θ)ᵀ w, w = R_x(φ)ᵀ b_body).
PhaseModel phase_model(const Eigen::Vector3d& s_reference, const Eigen::Vector3d& w,
                       const Eigen::Matrix3d& heading) {
  const Eigen::Vector3d s = heading * s_reference;
  return {(s.x() * w.x() + s.z() * w.z()) / kL1WavelengthM,
          (s.x() * w.z() - s.z() * w.x()) / kL1WavelengthM, s.y() * w.y() / kL1WavelengthM};
}

}  // namespace

GpsAttitudeSolver::GpsAttitudeSolver(const GpsAttitudeConfig& config)
    : config_(config),
      baseline_length_(config.baseline_body.norm()),
      heading_(table_from_reference(config.mount)),
      w_(body_from_table(config.mount).transpose() * config.baseline_body),
      tilt_(body_from_table(config.mount)),
      resolver_(config.ambiguity) {
  if (config.snr.enabled && config.snr.method == SnrMethod::regions) snr_.emplace(config.snr);
  if (config.snr.enabled && config.snr.method == SnrMethod::reflector_model) {
    reflector_.emplace(config.snr.reflector, config.baseline_body);
    reflector_attitude_ = AngleTracker(config.snr.reflector.attitude_smoothing_s);
  }
}

void GpsAttitudeSolver::survey(const MeasurementRecord& record) {
  const double c = std::cos(config_.survey_theta_rad), s = std::sin(config_.survey_theta_rad);
  for (int j = 0; j < record.gps.count; ++j) {
    const GpsObservation& o = record.gps.observations[static_cast<std::size_t>(j)];
    const double r = o.differential_phase_cycles - models_[static_cast<std::size_t>(j)].at(c, s);
    survey_sum_ += std::polar(1.0, 2.0 * std::numbers::pi * r);
    ++survey_samples_;
  }
  if (survey_samples_ > 0) surveyed_bias_cycles_ = std::arg(survey_sum_) / (2.0 * std::numbers::pi);
}

bool GpsAttitudeSolver::solve_single_axis(const GpsMeasurements& gps, double bias, double& theta,
                                          int max_iterations) {
  if (max_iterations < 1) throw std::invalid_argument("solve_single_axis: max_iterations < 1");
  const bool with_bias = config_.estimate_line_bias;
  double extra_bias = 0.0;
  // HᵀH for h = (∂pred/∂θ, 1): [n00 n01; n01 used] (the bias column only with the bias).
  double n00 = 0.0, n01 = 0.0;
  int used = 0;
  double weight_sum = 0.0;  // Σ w over the fixed observations (the bias column's HᵀWH entry)
  // Newton from the previous attitude: the Gauss–Newton matrix HᵀH plus the residuals'
  // curvature Σ r (a cos θ + b sin θ), so convergence stays quadratic with multipath in the
  // residuals (Gauss–Newton alone converges only linearly then, by their share of the
  // curvature). Two iterations at 1 Hz; it stops once a step is below 1e-10 rad, which
  // leaves an error of the order of its square. Far from the solution the curvature can be
  // negative enough to spoil the step; there it is left out (a Gauss–Newton step, see below).
  // The 2 × 2 system is solved in closed form.
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    const SinCos at = trig_(theta);
    const double c = at.cos, s = at.sin;
    double r0 = 0.0, r1 = 0.0, curvature = 0.0;
    n00 = n01 = 0.0;
    used = 0;
    weight_sum = 0.0;
    for (int j = 0; j < gps.count; ++j) {
      if (!solution_.fixed[static_cast<std::size_t>(j)]) continue;
      const PhaseModel& m = models_[static_cast<std::size_t>(j)];
      const double r =
          solution_.corrected_phase_cycles[static_cast<std::size_t>(j)] - extra_bias - m.at(c, s);
      const double h = m.rate(c, s);
      const double w = weights_[static_cast<std::size_t>(j)];
      n00 += w * h * h;
      n01 += w * h;
      r0 += w * h * r;
      r1 += w * r;
      curvature += w * r * (m.a * c + m.b * s);
      weight_sum += w;
      ++used;
    }
    const double n11 = with_bias ? weight_sum : 1.0;
    if (!with_bias) n01 = r1 = 0.0;
    if (used < (with_bias ? 2 : 1) || std::abs(n00 * n11 - n01 * n01) < 1e-12) return false;
    // The curvature may only lower the θθ entry of the matrix by half of what θ alone is
    // determined by, the Schur complement n00 − n01²/n11 (n00 without the bias): the matrix
    // then stays positive definite and the step goes downhill.
    const double schur = n00 - n01 * n01 / n11;
    const double m00 = curvature > -0.5 * schur ? n00 + curvature : n00;
    const double det = m00 * n11 - n01 * n01;
    const double delta_theta = (n11 * r0 - n01 * r1) / det;
    theta += delta_theta;
    extra_bias += (m00 * r1 - n01 * r0) / det;
    newton_00_ = m00;
    if (std::abs(delta_theta) < 1e-10) break;
  }
  const double n11 = with_bias ? weight_sum : 1.0;
  const double variance = n11 / (n00 * n11 - n01 * n01);  // (HᵀWH)⁻¹ for θ
  normal_00_ = n00;
  normal_01_ = n01;
  normal_11_ = n11;
  solution_.adop = baseline_length_ / kL1WavelengthM * std::sqrt(std::max(variance, 0.0));
  solution_.satellites_used = used;
  solution_.line_bias_cycles = bias + extra_bias;
  // Residuals with the final estimate.
  const SinCos at = trig_(theta);
  const double c = at.cos, s = at.sin;
  double sum_sq = 0.0;
  for (int j = 0; j < gps.count; ++j) {
    if (!solution_.fixed[static_cast<std::size_t>(j)]) continue;
    solution_.corrected_phase_cycles[static_cast<std::size_t>(j)] -= extra_bias;
    const double r = solution_.corrected_phase_cycles[static_cast<std::size_t>(j)] -
                     models_[static_cast<std::size_t>(j)].at(c, s);
    sum_sq += r * r;
  }
  solution_.residual_rms_cycles = std::sqrt(sum_sq / used);
  theta = std::remainder(theta, 2.0 * std::numbers::pi);
  return std::isfinite(theta);
}

bool GpsAttitudeSolver::solve_three_dimensional(const GpsMeasurements& gps, double bias,
                                                double& theta) {
  const bool with_bias = config_.estimate_line_bias;
  Eigen::Matrix4d normal = Eigen::Matrix4d::Zero();
  Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
  int used = 0;
  for (int j = 0; j < gps.count; ++j) {
    if (!solution_.fixed[static_cast<std::size_t>(j)]) continue;
    const GpsObservation& o = gps.observations[static_cast<std::size_t>(j)];
    Eigen::Vector4d h;
    h << o.line_of_sight / kL1WavelengthM, with_bias ? 1.0 : 0.0;
    const double w = weights_[static_cast<std::size_t>(j)];
    normal += w * h * h.transpose();
    rhs += w * h * solution_.corrected_phase_cycles[static_cast<std::size_t>(j)];
    ++used;
  }
  if (!with_bias) normal(3, 3) = 1.0;
  if (used < (with_bias ? 4 : 3)) return false;
  const Eigen::FullPivLU<Eigen::Matrix4d> lu(normal);
  if (lu.rcond() < 1e-12) return false;
  const Eigen::Vector4d x = lu.solve(rhs);
  const Eigen::Matrix4d covariance = lu.inverse();
  const Eigen::Vector3d b = x.head<3>();
  solution_.baseline_m = b;
  // θ from b: in the table-base frame b_tab = R_y(θ)ᵀ w, so θ = arg(w_x + i w_z) − arg(b_x + i
  // b_z).
  const Eigen::Vector3d& w = w_;
  const Eigen::Vector3d b_tab = heading_ * b;
  theta = std::remainder(std::atan2(w.z(), w.x()) - std::atan2(b_tab.z(), b_tab.x()),
                         2.0 * std::numbers::pi);
  const double rho2 = b_tab.x() * b_tab.x() + b_tab.z() * b_tab.z();
  const Eigen::Vector3d dtheta_dbtab(b_tab.z() / rho2, 0.0, -b_tab.x() / rho2);
  const Eigen::Vector3d dtheta_db = heading_.transpose() * dtheta_dbtab;
  solution_.adop =
      baseline_length_ / kL1WavelengthM *
      std::sqrt(std::max(dtheta_db.dot(covariance.topLeftCorner<3, 3>() * dtheta_db), 0.0));
  solution_.satellites_used = used;
  solution_.line_bias_cycles = bias + (with_bias ? x(3) : 0.0);
  double sum_sq = 0.0;
  for (int j = 0; j < gps.count; ++j) {
    if (!solution_.fixed[static_cast<std::size_t>(j)]) continue;
    const GpsObservation& o = gps.observations[static_cast<std::size_t>(j)];
    if (with_bias) solution_.corrected_phase_cycles[static_cast<std::size_t>(j)] -= x(3);
    const double r = solution_.corrected_phase_cycles[static_cast<std::size_t>(j)] -
                     b.dot(o.line_of_sight) / kL1WavelengthM;
    sum_sq += r * r;
  }
  solution_.residual_rms_cycles = std::sqrt(sum_sq / used);
  return std::isfinite(theta);
}

void GpsAttitudeSolver::direction(const Eigen::Vector3d& s_reference, double theta, double& azimuth,
                                  double& elevation, double& d_azimuth, double& d_elevation) const {
  const double c = std::cos(theta), s = std::sin(theta);
  Eigen::Matrix3d r_y, dr_y;
  r_y << c, 0, -s, 0, 1, 0, s, 0, c;
  dr_y << -s, 0, -c, 0, 0, 0, c, 0, -s;
  const Eigen::Vector3d h = heading_ * s_reference;
  const Eigen::Vector3d d = tilt_ * (r_y * h);
  const Eigen::Vector3d dd = tilt_ * (dr_y * h);
  azimuth = azimuth_of(d);
  elevation = elevation_of(d);
  const double horizontal2 = d.x() * d.x() + d.y() * d.y();
  d_azimuth = horizontal2 > 1e-24 ? (d.y() * dd.x() - d.x() * dd.y()) / horizontal2 : 0.0;
  d_elevation = horizontal2 > 1e-24 ? dd.z() / std::sqrt(horizontal2) : 0.0;
}

void GpsAttitudeSolver::compensate_lut(const GpsMeasurements& gps, double bias, double& theta) {
  const LutConfig& lut = config_.lut;
  const MultipathTable& table = *lut.table;
  const int n = gps.count;
  const double theta0 = theta;
  const auto uncompensated = solution_.corrected_phase_cycles;
  const GpsAttitudeSolution before = solution_;
  // Corrections at an attitude; with gradient, also k_j = ∂c_j/∂θ.
  std::array<double, kMaxTrackedSatellites> correction{}, k{};
  const auto look_up = [&](double at) {
    int found = 0;
    for (int j = 0; j < n; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      correction[jj] = 0.0;
      k[jj] = 0.0;
      if (!solution_.fixed[jj]) continue;
      double az, el, d_az, d_el;
      if (at == reference_theta_) {  // the directions of the reference block, already computed
        az = solution_.antenna_azimuth_rad[jj];
        el = solution_.antenna_elevation_rad[jj];
        d_az = reference_d_azimuth_[jj];
        d_el = reference_d_elevation_[jj];
      } else {
        direction(gps.observations[jj].line_of_sight, at, az, el, d_az, d_el);
      }
      const LutLookup v = table.lookup(az, el, lut.interpolation);
      if (!v.found) continue;
      correction[jj] = v.value_cycles;
      k[jj] = v.d_azimuth * d_az + v.d_elevation * d_el;
      ++found;
    }
    return found;
  };
  // The bound and the exact eigenvalue at the uncompensated attitude.
  const int found_at_start = look_up(theta0);
  {
    const double c = std::cos(theta0), s = std::sin(theta0);
    const double det_newton = newton_00_ * normal_11_ - normal_01_ * normal_01_;
    double k_norm2 = 0.0, g_norm2 = 0.0, eigenvalue = 0.0;
    for (int j = 0; j < n; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      if (!solution_.fixed[jj]) continue;
      // ∂θ/∂Δφ_j, the θ row of the Newton matrix's inverse times h_j (with the residuals'
      // curvature, which Δφ moves too: it is the derivative of the solution actually found).
      // ‖g‖ = √(Σ g_j²); for the Gauss–Newton matrix it would be σ_θ = √((HᵀH)⁻¹_θθ).
      const double g =
          weights_[jj] * (normal_11_ * models_[jj].rate(c, s) - normal_01_) / det_newton;
      k_norm2 += k[jj] * k[jj];
      g_norm2 += g * g;
      eigenvalue += g * k[jj];
    }
    solution_.lut_bound = std::sqrt(g_norm2) * std::sqrt(k_norm2);
    solution_.lut_eigenvalue = eigenvalue;
  }
  const bool iterate = lut.iterate && !lut.lookup_at_known_attitude && solution_.lut_bound < 1.0;
  double at = lut.lookup_at_known_attitude ? config_.survey_theta_rad : theta0;
  const double bound = solution_.lut_bound, eigenvalue = solution_.lut_eigenvalue;
  int iterations = 0;
  for (;;) {
    // The first pass from the uncompensated attitude reuses the lookups of the bound.
    const int found = iterations == 0 && at == theta0 ? found_at_start : look_up(at);
    for (int j = 0; j < n; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      solution_.corrected_phase_cycles[jj] = uncompensated[jj] - correction[jj];
    }
    double next = theta;
    ++iterations;
    if (!solve_single_axis(gps, bias, next)) {
      // The compensated geometry failed to solve: keep the uncompensated solution.
      solution_ = before;
      theta = theta0;
      solution_.lut_bound = bound;
      solution_.lut_eigenvalue = eigenvalue;
      return;
    }
    solution_.lut_corrected = found;
    solution_.lut_correction_cycles = correction;
    // The pass's bias unknown is relative to the phases of the first solution, from which
    // that solution's own bias estimate was already taken out.
    solution_.line_bias_cycles += before.line_bias_cycles - bias;
    const double change = std::abs(std::remainder(next - at, 2.0 * std::numbers::pi));
    theta = next;
    if (!iterate || change < lut.tolerance_rad || iterations >= lut.max_iterations) break;
    at = next;
  }
  // The reported corrected phases stay those before compensation.
  solution_.corrected_phase_cycles = uncompensated;
  solution_.lut_iterations = iterations;
  solution_.lut_iterated = iterate && iterations > 1;
  solution_.lut_bound = bound;
  solution_.lut_eigenvalue = eigenvalue;
}

void GpsAttitudeSolver::compensate_snr(const GpsMeasurements& gps, double bias, double first_bias,
                                       double& theta) {
  const int n = gps.count;
  int corrected = 0;
  if (reflector_) {
    // The lines of sight in the body frame, at the attitude before the compensation through
    // the tracker (the known one on a fixed table).
    const double at = config_.attitude_known ? config_.survey_theta_rad
                                             : reflector_attitude_.predict(t_s_, theta);
    const Eigen::Matrix3d body_from_reference = tilt_ * frame_rotation_y(at) * heading_;
    std::array<Eigen::Vector3d, kMaxTrackedSatellites> s_body;
    s_body.fill(Eigen::Vector3d::Zero());
    for (int j = 0; j < n; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      s_body[jj] = body_from_reference * gps.observations[jj].line_of_sight;
    }
    corrected = reflector_->update(t_s_, gps, s_body, solution_.fixed, reflector_out_);
    // The report copied once per fit, not every epoch.
    if (static_cast<int>(reflector_->fits().size()) != solution_.snr_fits) {
      solution_.snr_fits = static_cast<int>(reflector_->fits().size());
      solution_.snr_fit = reflector_->fits().back();
    }
    // solution_.snr was reset by begin_epoch().
    for (int j = 0; j < n; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      solution_.snr[jj].reflector = reflector_out_[jj];
      solution_.snr[jj].correction_cycles = reflector_out_[jj].correction_cycles;
    }
  } else {
    corrected = snr_->correct(gps, solution_.fixed, solution_.snr);
  }
  const auto uncompensated = solution_.corrected_phase_cycles;
  // What the regressions learn (below): each satellite's phase before the SNR correction (after
  // the table's) against the attitude before it, so that no correction feeds back into the
  // regression it came from. (Against the attitude after it the single-reflector scenario
  // measured about one point less reduction over 6 h.)
  const double theta_before = theta;
  const double bias_change = solution_.line_bias_cycles - first_bias;
  if (corrected > 0) {
    // What the solution below changes, kept in case it fails.
    const double adop = solution_.adop, rms = solution_.residual_rms_cycles,
                 line_bias = solution_.line_bias_cycles;
    const int used = solution_.satellites_used;
    for (int j = 0; j < n; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      solution_.corrected_phase_cycles[jj] = uncompensated[jj] -
                                             solution_.lut_correction_cycles[jj] -
                                             solution_.snr[jj].correction_cycles;
    }
    // One Newton step from the solution before the correction, which has converged. The step
    // leaves an error of the order of its square: over 24 h of snr_leo.yaml with the reflector
    // model 3.6e-6 rad rms against steps of 3.1e-3 rad rms (at most 4.2e-5 rad, after a step of
    // 1.35e-2 rad), 0.2 % of the LS attitude's error; 6e-7 and 9e-7 rad rms at the facility and
    // with one reflector. Iterating on to a step below 1e-10 rad took two more passes over the
    // satellites and two more sincos, half the compensated epoch's LS cost.
    double next = theta;
    if (solve_single_axis(gps, bias, next, 1)) {
      theta = next;
      solution_.snr_corrected = corrected;
      // The bias unknown is relative to the first solution's phases (as in compensate_lut()).
      solution_.line_bias_cycles += first_bias - bias;
    } else {
      // The compensated geometry failed to solve: keep the solution before it.
      solution_.adop = adop;
      solution_.residual_rms_cycles = rms;
      solution_.line_bias_cycles = line_bias;
      solution_.satellites_used = used;
      for (int j = 0; j < n; ++j)
        solution_.snr[static_cast<std::size_t>(j)].correction_cycles = 0.0;
    }
    // The reported corrected phases stay those before compensation.
    solution_.corrected_phase_cycles = uncompensated;
  }
  // The reflector model's attitude tracker learns the compensated attitude.
  if (reflector_) reflector_attitude_.update(t_s_, theta);
  if (!snr_ || !snr_->learns()) return;
  // The residuals and the geometry at the attitude before the SNR correction, N = HᵀH formed
  // from the same partials (the solver's own normal matrix is that of its last solution,
  // the compensated one), so that P = I − H N⁻¹ Hᵀ is the projection these residuals are in.
  const double c = std::cos(theta_before), s = std::sin(theta_before);
  SnrLsGeometry geometry;
  geometry.with_bias = config_.estimate_line_bias;
  std::array<double, kMaxTrackedSatellites> residual;
  residual.fill(std::numeric_limits<double>::quiet_NaN());
  int used = 0;
  for (int j = 0; j < n; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    if (!solution_.fixed[jj]) continue;
    const double h = models_[jj].rate(c, s);
    geometry.h[jj] = h;
    geometry.n00 += h * h;
    geometry.n01 += h;
    ++used;
    residual[jj] = uncompensated[jj] - solution_.lut_correction_cycles[jj] - bias_change -
                   models_[jj].at(c, s);
  }
  if (geometry.with_bias) {
    geometry.n11 = used;
  } else {
    geometry.n01 = 0.0;
  }
  // As the solver requires of its own normal matrix.
  if (!(std::abs(geometry.n00 * geometry.n11 - geometry.n01 * geometry.n01) >= 1e-12)) return;
  snr_->learn(gps, residual, geometry, solution_.snr);
}

const GpsAttitudeSolution& GpsAttitudeSolver::update(const MeasurementRecord& record) {
  const GpsMeasurements& gps = record.gps;
  const double t_s = to_seconds(record.t_ns);
  t_s_ = t_s;
  begin_epoch(gps, t_s);
  const bool surveying =
      config_.line_bias_mode == LineBiasMode::self_survey && t_s < config_.survey_duration_s;
  const double bias = line_bias(record, surveying);
  resolver_.forget_absent(gps);
  if (gps.count < std::max(needed_satellites(), 2)) {
    return reject(SolutionStatus::too_few_satellites);
  }
  double theta = have_theta_ ? last_theta_ : 0.0;
  const SolutionStatus resolved = resolve(gps, bias, theta);
  if (resolved != SolutionStatus::ok) return reject(resolved);
  if (!acceptable_adop()) {
    solution_.theta_rad = theta;
    return reject(SolutionStatus::singular_geometry);
  }
  reference_directions(gps, theta);
  compensate_multipath(gps, bias, surveying, theta);
  return accept(theta, surveying);
}

void GpsAttitudeSolver::begin_epoch(const GpsMeasurements& gps, double t_s) {
  solution_.valid = false;
  solution_.cold_search = false;
  solution_.satellites_used = 0;
  solution_.fixed.fill(false);
  solution_.integer.fill(0);
  solution_.corrected_phase_cycles.fill(0.0);
  solution_.lut_correction_cycles.fill(0.0);
  solution_.antenna_azimuth_rad.fill(std::numeric_limits<double>::quiet_NaN());
  solution_.antenna_elevation_rad.fill(std::numeric_limits<double>::quiet_NaN());
  solution_.reference_residual_cycles.fill(std::numeric_limits<double>::quiet_NaN());
  solution_.lut_corrected = 0;
  solution_.lut_bound = 0.0;
  solution_.lut_eigenvalue = 0.0;
  solution_.lut_iterations = 0;
  solution_.lut_iterated = false;
  solution_.snr_corrected = 0;
  if (snr_) snr_->observe(t_s, gps, solution_.snr);
  if (reflector_) {
    // Filled by compensate_snr(), for the epoch's observations only: the entries that the
    // epochs before may have filled are reset, not all of them (each over 200 bytes).
    const auto count = static_cast<std::size_t>(std::clamp(gps.count, 0, kMaxTrackedSatellites));
    std::fill_n(solution_.snr.begin(), std::max(count, snr_filled_), SnrObservation{});
    snr_filled_ = count;
  }
  for (int j = 0; j < gps.count; ++j) {
    const GpsObservation& o = gps.observations[static_cast<std::size_t>(j)];
    models_[static_cast<std::size_t>(j)] = phase_model(o.line_of_sight, w_, heading_);
    double w = 1.0;
    if (config_.elevation_weighting) {
      const double sin_el = std::max(std::abs(o.line_of_sight.z()), 0.05);  // 3 deg at least
      w = 2.0 / (1.0 + 1.0 / (sin_el * sin_el));
    }
    weights_[static_cast<std::size_t>(j)] = w;
  }
}

double GpsAttitudeSolver::line_bias(const MeasurementRecord& record, bool surveying) {
  double bias = 0.0;
  switch (config_.line_bias_mode) {
    case LineBiasMode::none:
      break;
    case LineBiasMode::known:
      bias = config_.known_line_bias_cycles;
      break;
    case LineBiasMode::self_survey:
      if (surveying) survey(record);
      bias = surveyed_bias_cycles_;
      break;
  }
  solution_.line_bias_cycles = bias;
  return bias;
}

int GpsAttitudeSolver::needed_satellites() const {
  return (config_.three_dimensional ? 3 : 1) + (config_.estimate_line_bias ? 1 : 0);
}

int GpsAttitudeSolver::load_fixes(const GpsMeasurements& gps, double bias) {
  return resolver_.load(gps, bias, solution_.fixed, solution_.integer,
                        solution_.corrected_phase_cycles);
}

bool GpsAttitudeSolver::solve(const GpsMeasurements& gps, double bias, double& theta) {
  return config_.three_dimensional ? solve_three_dimensional(gps, bias, theta)
                                   : solve_single_axis(gps, bias, theta);
}

SolutionStatus GpsAttitudeSolver::resolve(const GpsMeasurements& gps, double bias, double& theta) {
  if (config_.ambiguity.search_every_epoch) resolver_.forget_all();
  const int needed = needed_satellites();
  int fixed = load_fixes(gps, bias);
  if (have_theta_ && fixed > 0 &&
      resolver_.forget_jumps(gps, models_, trig_(last_theta_), solution_.fixed,
                             solution_.corrected_phase_cycles)) {
    fixed = load_fixes(gps, bias);
  }
  bool solved = fixed >= needed && solve(gps, bias, theta);
  if (solved && resolver_.forget_slips(gps, models_, trig_(theta), solution_.fixed,
                                       solution_.corrected_phase_cycles)) {
    fixed = load_fixes(gps, bias);
    solved = fixed >= std::max(needed, 2) && solve(gps, bias, theta);
  }
  if (!solved || fixed < std::max(needed, 2)) return cold_start(gps, bias, theta);
  if (resolver_.fix_new(gps, models_, solution_.line_bias_cycles, trig_(theta), solution_.fixed)) {
    load_fixes(gps, bias);
    solved = solve(gps, bias, theta);
  }
  return solved ? SolutionStatus::ok : SolutionStatus::singular_geometry;
}

SolutionStatus GpsAttitudeSolver::cold_start(const GpsMeasurements& gps, double bias,
                                             double& theta) {
  solution_.cold_search = true;
  double searched = 0.0;
  if (!resolver_.cold_search(gps, models_, bias, searched)) {
    return SolutionStatus::ambiguity_unresolved;
  }
  theta = searched;
  load_fixes(gps, bias);
  return solve(gps, bias, theta) ? SolutionStatus::ok : SolutionStatus::singular_geometry;
}

bool GpsAttitudeSolver::acceptable_adop() const {
  return !(solution_.adop > config_.max_adop || !std::isfinite(solution_.adop));
}

void GpsAttitudeSolver::reference_directions(const GpsMeasurements& gps, double theta) {
  if (!config_.lut.table && !config_.attitude_known) return;
  // Directions and residuals at the reference attitude, before any compensation.
  const double at = config_.attitude_known ? config_.survey_theta_rad : theta;
  reference_theta_ = at;
  const double c = std::cos(at), s = std::sin(at);
  for (int j = 0; j < gps.count; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    if (!solution_.fixed[jj]) continue;
    direction(gps.observations[jj].line_of_sight, at, solution_.antenna_azimuth_rad[jj],
              solution_.antenna_elevation_rad[jj], reference_d_azimuth_[jj],
              reference_d_elevation_[jj]);
    solution_.reference_residual_cycles[jj] =
        solution_.corrected_phase_cycles[jj] - models_[jj].at(c, s);
  }
}

void GpsAttitudeSolver::compensate_multipath(const GpsMeasurements& gps, double bias,
                                             bool surveying, double& theta) {
  const double first_bias = solution_.line_bias_cycles;
  if (config_.lut.table && !config_.three_dimensional && !surveying) {
    compensate_lut(gps, bias, theta);
  }
  if ((snr_ || reflector_) && !config_.three_dimensional)
    compensate_snr(gps, bias, first_bias, theta);
}

const GpsAttitudeSolution& GpsAttitudeSolver::accept(double theta, bool surveying) {
  solution_.theta_rad = theta;
  solution_.valid = true;
  solution_.status = surveying ? SolutionStatus::surveying : SolutionStatus::ok;
  have_theta_ = true;
  last_theta_ = theta;
  return solution_;
}

const GpsAttitudeSolution& GpsAttitudeSolver::reject(SolutionStatus status) {
  solution_.status = status;
  return solution_;
}

}  // namespace gpsatt
