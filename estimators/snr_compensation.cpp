#include "estimators/snr_compensation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gpsatt {

SnrCompensator::SnrCompensator(const SnrConfig& config) : config_(config) {
  if (config.scaling == SnrScaling::automatic && config.regression == SnrRegression::joint)
    joint_.emplace(config.lead && config.derivative == SnrDerivative::kalman ? 3 : 2,
                   config.joint_memory_samples);
  satellites_.reserve(33);
  for (int prn = 0; prn < 33; ++prn) satellites_.emplace_back(config);
}

std::array<double, JointRegression::kMaxTerms> SnrCompensator::terms(
    const SnrObservation& r) const {
  if (joint_->terms() == 3) return {r.rate, r.acceleration, 1.0};
  return {r.rate, 1.0, 0.0};
}

void SnrCompensator::observe(double t_s, const GpsMeasurements& gps,
                             std::array<SnrObservation, kMaxTrackedSatellites>& out) {
  const double sigma_db2 = config_.cn0_noise_db * config_.cn0_noise_db +
                           config_.cn0_resolution_db * config_.cn0_resolution_db / 12.0;
  for (int j = 0; j < gps.count; ++j) {
    const GpsObservation& o = gps.observations[static_cast<std::size_t>(j)];
    Satellite& sat = satellites_[static_cast<std::size_t>(o.prn)];
    // A new pass, or a gap of more than ten intervals: start again.
    if (!sat.tracking || sat.pass != o.pass || t_s - sat.last_t_s > 10.0 * config_.interval_s) {
      sat.tracking = true;
      sat.pass = o.pass;
      sat.samples = 0;
      sat.kalman.reset();
      sat.kalman_k.reset();
      sat.window.reset();
      sat.regression.reset();
      sat.raw_regression.reset();
      sat.predictor_regression.reset();
      if (joint_) joint_->clear(o.prn);
      sat.smoothed = false;
    }
    const double a1 = amplitude_from_cn0(o.cn0_dbhz[0]), a2 = amplitude_from_cn0(o.cn0_dbhz[1]);
    const double da = a1 - a2;
    const double elevation = o.elevation_rad();
    if (sat.samples > 0 && elevation != sat.last_elevation)
      sat.rising = elevation > sat.last_elevation;
    sat.last_elevation = elevation;
    sat.last_t_s = t_s;
    ++sat.samples;
    SnrObservation& r = out[static_cast<std::size_t>(j)];
    r = SnrObservation{};
    r.differential_amplitude = da;
    r.elevation_rising = sat.rising;
    const double variance = (a1 * a1 + a2 * a2) * kLnAmplitudePerDb * kLnAmplitudePerDb * sigma_db2;
    if (learns()) {  // k's own differentiator, for the regression only
      sat.kalman_k.update(t_s, da, variance);
      r.k_rate = sat.kalman_k.rate();
      r.k_rate_noise_variance = sat.kalman_k.rate_noise_variance();
    }
    if (config_.derivative == SnrDerivative::kalman) {
      sat.kalman.update(t_s, da, variance);
      r.rate_valid = sat.samples >= config_.settle_samples;
      r.rate = sat.kalman.rate();
      r.acceleration = sat.kalman.acceleration();
    } else {
      r.rate_valid = sat.window.push(da) && sat.samples >= config_.settle_samples;
      r.rate = r.rate_valid ? sat.window.slope() : 0.0;
    }
    if (!r.rate_valid) r.rate = r.acceleration = 0.0;
  }
}

int SnrCompensator::correct(const GpsMeasurements& gps,
                            const std::array<bool, kMaxTrackedSatellites>& used,
                            std::array<SnrObservation, kMaxTrackedSatellites>& out) const {
  constexpr double kTwoPi = 2.0 * 3.14159265358979323846;
  const bool joint = joint_.has_value();
  // The joint regression's coefficients, once for the satellites it holds enough pairs of.
  std::array<int, JointRegression::kMaxSolved> slots{};
  std::array<std::size_t, JointRegression::kMaxSolved> index{};
  std::array<std::array<double, JointRegression::kMaxTerms>, JointRegression::kMaxSolved>
      coefficients{};
  std::size_t solved = 0;
  if (joint) {
    for (int j = 0; j < gps.count && solved < slots.size(); ++j) {
      const auto jj = static_cast<std::size_t>(j);
      const int prn = gps.observations[jj].prn;
      if (!out[jj].rate_valid || !used[jj] || joint_->weight(prn) < config_.classifier.min_samples)
        continue;
      slots[solved] = prn;
      index[solved] = jj;
      ++solved;
    }
    if (!joint_->solve(std::span(slots.data(), solved), std::span(coefficients.data(), solved)))
      solved = 0;
  }
  int corrected = 0;
  for (int j = 0; j < gps.count; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    SnrObservation& r = out[jj];
    if (!r.rate_valid || !used[jj]) continue;
    if (config_.scaling == SnrScaling::fixed) {
      r.k_abs = config_.k_abs;
      r.correction_cycles = (r.elevation_rising ? 1.0 : -1.0) * r.rate / config_.k_abs / kTwoPi;
      ++corrected;
      continue;
    }
    const Satellite& sat = satellites_[static_cast<std::size_t>(gps.observations[jj].prn)];
    r.fit = sat.regression.fit();
    r.region = config_.classifier.classify(r.fit);
    r.k_slope = sat.raw_regression.fit().slope_deattenuated;
    r.k_abs = r.k_slope != 0.0 ? 1.0 / (kTwoPi * std::abs(r.k_slope)) : 0.0;
    const auto* hit =
        std::find(index.begin(), index.begin() + static_cast<std::ptrdiff_t>(solved), jj);
    const bool modelled = hit != index.begin() + static_cast<std::ptrdiff_t>(solved);
    if (modelled) {
      const auto& c = coefficients[static_cast<std::size_t>(hit - index.begin())];
      const auto t = terms(r);
      r.modelled = true;
      r.model_cycles = 0.0;
      for (int i = 0; i + 1 < joint_->terms(); ++i)
        r.model_cycles += c[static_cast<std::size_t>(i)] * t[static_cast<std::size_t>(i)];
      r.correction_slope = c[0];
    }
    if (r.region != SnrRegion::r1 && r.region != SnrRegion::r2) continue;
    if (joint) {
      if (!modelled) continue;
      r.correction_cycles = r.model_cycles;
    } else {
      // The raw pairs' slope, not the low-passed pairs': the latter, applied to the raw
      // derivative, over-corrects by the derivative's noise (1 to 2 points less reduction on
      // the three SNR scenarios).
      r.correction_slope = sat.predictor_regression.fit().slope;
      r.correction_cycles = r.correction_slope * r.rate;
    }
    if (r.region == SnrRegion::r2 && config_.compensate_offset) r.correction_cycles += r.fit.offset;
    ++corrected;
  }
  return corrected;
}

void SnrCompensator::learn(const GpsMeasurements& gps,
                           const std::array<double, kMaxTrackedSatellites>& residual_cycles,
                           const SnrLsGeometry& geometry,
                           std::array<SnrObservation, kMaxTrackedSatellites>& out) {
  if (!learns()) return;
  const bool joint = joint_.has_value();
  std::array<int, kMaxTrackedSatellites> slots{};
  std::array<std::size_t, kMaxTrackedSatellites> index{};
  std::array<std::array<double, JointRegression::kMaxTerms>, kMaxTrackedSatellites> rows_terms{};
  std::array<double, kMaxTrackedSatellites> raw{};
  std::size_t rows = 0;
  const SnrLsGeometry::Coupling coupling(geometry);
  for (int j = 0; j < gps.count; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    SnrObservation& r = out[jj];
    r.residual_cycles = std::numeric_limits<double>::quiet_NaN();
    if (std::isnan(residual_cycles[jj])) continue;
    // Over the redundancy number 1 − (H N⁻¹ Hᵀ)_jj: the LS solution absorbs that share of a
    // satellite's own error, so that the residual alone would understate its multipath (by
    // about 1/n for n satellites). The per-satellite regressions learn from that.
    const double redundancy = 1.0 - coupling(jj, jj);
    if (!(redundancy > 0.2)) continue;
    // With the joint model, what the solution absorbed of the other satellites' modelled
    // multipath put back: r_j = (1 − C_jj) m_j − Σ_k≠j C_jk m_k + noise, so that this leaves
    // m_j with only the unmodelled part of the others' leaking in.
    double leaked = 0.0;
    for (int k = 0; k < gps.count; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      if (k != j && !std::isnan(residual_cycles[kk]))
        leaked += coupling(jj, kk) * out[kk].model_cycles;
    }
    const double residual = (residual_cycles[jj] + leaked) / redundancy;
    r.residual_cycles = residual;
    if (!r.rate_valid) continue;
    Satellite& sat = satellites_[static_cast<std::size_t>(gps.observations[jj].prn)];
    // A non-finite pair would spoil the joint normal equations of every satellite until this
    // one's next pass: it is left out (and so are its per-satellite pairs).
    if (!std::isfinite(residual)) continue;
    if (joint) {
      const auto row = terms(r);
      if (!std::all_of(row.begin(), row.end(), [](double v) { return std::isfinite(v); })) continue;
      slots[rows] = gps.observations[jj].prn;
      index[rows] = jj;
      raw[rows] = residual_cycles[jj];
      rows_terms[rows] = row;
      ++rows;
    }
    sat.raw_regression.push(r.k_rate, residual, r.k_rate_noise_variance);
    // The correction's own slope, which the joint regression replaces.
    if (!joint) sat.predictor_regression.push(r.rate, residual);
    // The regions: with the joint regression, from the residual against its multipath
    // estimate (which has the derivative's lag taken out), from the first epoch it has one.
    if (joint && !r.modelled) continue;
    const double x = joint ? r.model_cycles : r.rate;
    const double t_s = sat.last_t_s;
    if (!sat.smoothed || config_.smoothing_s <= 0.0) {
      sat.smooth_x = x;
      sat.smooth_y = residual;
      sat.smoothed = true;
    } else {
      const double w = -std::expm1(-(t_s - sat.smooth_t_s) / config_.smoothing_s);
      sat.smooth_x += w * (x - sat.smooth_x);
      sat.smooth_y += w * (residual - sat.smooth_y);
    }
    sat.smooth_t_s = t_s;
    sat.regression.push(sat.smooth_x, sat.smooth_y);
  }
  if (rows > 0) {
    joint_->add(std::span(slots.data(), rows), std::span(rows_terms.data(), rows),
                std::span(raw.data(), rows), std::span(index.data(), rows), geometry);
  }
}

}  // namespace gpsatt
