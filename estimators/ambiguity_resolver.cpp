#include "estimators/ambiguity_resolver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace gpsatt {
namespace {

double wrap_cycles(double x) { return x - std::nearbyint(x); }

}  // namespace

void AmbiguityResolver::forget_absent(const GpsMeasurements& gps) {
  std::array<bool, 33> present{};
  for (int j = 0; j < gps.count; ++j)
    present[static_cast<std::size_t>(gps.observations[static_cast<std::size_t>(j)].prn)] = true;
  for (std::size_t prn = 0; prn < fixes_.size(); ++prn) {
    if (!present[prn]) fixes_[prn].fixed = false;
  }
}

void AmbiguityResolver::forget_all() {
  for (Fix& f : fixes_) f.fixed = false;
}

int AmbiguityResolver::load(const GpsMeasurements& gps, double bias, PerObservation<bool>& fixed,
                            PerObservation<std::int64_t>& integer,
                            PerObservation<double>& phase_cycles) const {
  int count = 0;
  for (int j = 0; j < gps.count; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    const GpsObservation& o = gps.observations[jj];
    const Fix& fix = fixes_[static_cast<std::size_t>(o.prn)];
    const bool ok = fix.fixed && fix.pass == o.pass;
    fixed[jj] = ok;
    integer[jj] = ok ? fix.integer : 0;
    phase_cycles[jj] = o.differential_phase_cycles + static_cast<double>(fix.integer) - bias;
    count += ok ? 1 : 0;
  }
  return count;
}

bool AmbiguityResolver::forget_jumps(const GpsMeasurements& gps,
                                     const PerObservation<PhaseModel>& models,
                                     SinCos previous_attitude, const PerObservation<bool>& fixed,
                                     const PerObservation<double>& phase_cycles) {
  return forget_beyond(gps, models, previous_attitude, fixed, phase_cycles, true);
}

bool AmbiguityResolver::forget_slips(const GpsMeasurements& gps,
                                     const PerObservation<PhaseModel>& models, SinCos attitude,
                                     const PerObservation<bool>& fixed,
                                     const PerObservation<double>& phase_cycles) {
  return forget_beyond(gps, models, attitude, fixed, phase_cycles, false);
}

bool AmbiguityResolver::forget_beyond(const GpsMeasurements& gps,
                                      const PerObservation<PhaseModel>& models, SinCos attitude,
                                      const PerObservation<bool>& fixed,
                                      const PerObservation<double>& phase_cycles,
                                      bool less_median) {
  const int n = gps.count;
  const double c = attitude.cos, s = attitude.sin;
  // Uninitialised on purpose (zeroing them was a tenth of the check's time): r is read only
  // where fixed, where it is written first, and sorted only in [0, m).
  PerObservation<double> r;
  PerObservation<double> sorted;
  int m = 0;
  for (int j = 0; j < n; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    if (!fixed[jj]) continue;
    r[jj] = phase_cycles[jj] - models[jj].at(c, s);
    sorted[static_cast<std::size_t>(m++)] = r[jj];
  }
  if (m == 0) return false;
  double median = 0.0;
  if (less_median) {
    std::sort(sorted.begin(), sorted.begin() + m);
    median = m % 2 == 1 ? sorted[static_cast<std::size_t>(m / 2)]
                        : 0.5 * (sorted[static_cast<std::size_t>(m / 2 - 1)] +
                                 sorted[static_cast<std::size_t>(m / 2)]);
  }
  bool dropped = false;
  for (int j = 0; j < n; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    if (!fixed[jj]) continue;
    if (std::abs(r[jj] - median) > config_.slip_threshold_cycles) {
      fixes_[static_cast<std::size_t>(gps.observations[jj].prn)].fixed = false;
      dropped = true;
    }
  }
  return dropped;
}

bool AmbiguityResolver::cold_search(const GpsMeasurements& gps,
                                    const PerObservation<PhaseModel>& models, double bias,
                                    double& theta) {
  const int n = gps.count;
  if (n < config_.min_satellites) return false;
  std::array<double, kMaxTrackedSatellites> y;
  for (int j = 0; j < n; ++j) {
    y[static_cast<std::size_t>(j)] =
        gps.observations[static_cast<std::size_t>(j)].differential_phase_cycles - bias;
  }
  // The common offset at θ (0 unless config_.common_offset): the circular mean of the
  // wrapped residuals.
  const auto offset_at = [&](double c, double s) {
    if (!config_.common_offset) return 0.0;
    double sum_cos = 0.0, sum_sin = 0.0;
    for (int j = 0; j < n; ++j) {
      const double r =
          y[static_cast<std::size_t>(j)] - models[static_cast<std::size_t>(j)].at(c, s);
      sum_cos += std::cos(2.0 * std::numbers::pi * r);
      sum_sin += std::sin(2.0 * std::numbers::pi * r);
    }
    return std::atan2(sum_sin, sum_cos) / (2.0 * std::numbers::pi);
  };
  const auto cost_at = [&](double t) {
    const double c = std::cos(t), s = std::sin(t);
    const double offset = offset_at(c, s);
    double cost = 0.0;
    for (int j = 0; j < n; ++j) {
      const double r = wrap_cycles(y[static_cast<std::size_t>(j)] - offset -
                                   models[static_cast<std::size_t>(j)].at(c, s));
      cost += r * r;
    }
    return cost;
  };
  // Gauss–Newton on the wrapped residuals from a grid minimum (with the common offset, its
  // partials centred: the offset's own column projected out).
  const auto refine = [&](double t) {
    for (int iteration = 0; iteration < 8; ++iteration) {
      const double c = std::cos(t), s = std::sin(t);
      const double offset = offset_at(c, s);
      double mean_g = 0.0;
      if (config_.common_offset) {
        for (int j = 0; j < n; ++j) mean_g += models[static_cast<std::size_t>(j)].rate(c, s);
        mean_g /= n;
      }
      double hr = 0.0, hh = 0.0;
      for (int j = 0; j < n; ++j) {
        const auto& m = models[static_cast<std::size_t>(j)];
        const double r = wrap_cycles(y[static_cast<std::size_t>(j)] - offset - m.at(c, s));
        const double g = m.rate(c, s) - mean_g;
        hr += g * r;
        hh += g * g;
      }
      if (hh <= 0.0) break;
      const double step = hr / hh;
      t += step;
      if (std::abs(step) < 1e-12) break;
    }
    return t;
  };
  // All local minima of the cost over the whole circle, refined. A window about an a-priori
  // attitude is a prior that may only choose among candidates: the best minimum inside it must
  // be the best of the whole circle too (else the prior is contradicted, and the search
  // refuses), and beat the second best inside it by the ratio.
  const bool whole_circle = config_.search_half_width_rad >= std::numbers::pi;
  const double center = config_.search_center_rad;
  const double half_width = config_.search_half_width_rad;
  const auto in_window = [&](double t) {
    return whole_circle || std::abs(std::remainder(t - center, 2 * std::numbers::pi)) <= half_width;
  };
  const int cells = static_cast<int>(std::ceil(2.0 * std::numbers::pi / config_.grid_step_rad));
  const double step = 2.0 * std::numbers::pi / cells;
  const auto same = [&](double a, double b) {
    return std::abs(std::remainder(a - b, 2 * std::numbers::pi)) < 0.5 * step;
  };
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  double best_cost = kInfinity, second_cost = kInfinity, best_outside = kInfinity;
  double best_theta = 0.0;
  double previous = cost_at(-std::numbers::pi - step);
  double current = cost_at(-std::numbers::pi);
  for (int k = 0; k < cells; ++k) {
    const double t = -std::numbers::pi + k * step;
    const double next = cost_at(t + step);
    if (current <= previous && current <= next) {
      const double at = refine(t);
      const double refined = cost_at(at);
      if (!in_window(at)) {
        best_outside = std::min(best_outside, refined);
      } else if (best_cost < kInfinity && same(at, best_theta)) {
        best_cost = std::min(best_cost, refined);  // the same minimum, reached twice
      } else if (refined < best_cost) {
        second_cost = best_cost;
        best_cost = refined;
        best_theta = at;
      } else if (refined < second_cost) {
        second_cost = refined;
      }
    }
    previous = current;
    current = next;
  }
  if (best_cost == kInfinity || best_outside < best_cost) return false;
  const double rms = std::sqrt(best_cost / n);
  if (rms > config_.max_residual_rms_cycles) return false;
  // Whole circle: the ratio against the runner-up anywhere; with a window, inside it.
  if (second_cost < config_.ratio_threshold * std::max(best_cost, 1e-300)) return false;
  theta = best_theta;
  const double c = std::cos(theta), s = std::sin(theta);
  const double offset = offset_at(c, s);
  for (int j = 0; j < n; ++j) {
    const GpsObservation& o = gps.observations[static_cast<std::size_t>(j)];
    Fix& fix = fixes_[static_cast<std::size_t>(o.prn)];
    fix.fixed = true;
    fix.pass = o.pass;
    fix.integer = static_cast<std::int64_t>(std::nearbyint(
        models[static_cast<std::size_t>(j)].at(c, s) - y[static_cast<std::size_t>(j)] + offset));
  }
  return true;
}

bool AmbiguityResolver::fix_new(const GpsMeasurements& gps,
                                const PerObservation<PhaseModel>& models, double bias,
                                SinCos attitude, const PerObservation<bool>& fixed) {
  const double c = attitude.cos, s = attitude.sin;
  bool added = false;
  for (int j = 0; j < gps.count; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    if (fixed[jj]) continue;
    const GpsObservation& o = gps.observations[jj];
    const double predicted = models[jj].at(c, s);
    const double y = o.differential_phase_cycles - bias;
    const double m = std::nearbyint(predicted - y);
    if (std::abs(y + m - predicted) < config_.new_fix_threshold_cycles) {
      fixes_[static_cast<std::size_t>(o.prn)] = {true, o.pass, static_cast<std::int64_t>(m)};
      added = true;
    }
  }
  return added;
}

}  // namespace gpsatt
