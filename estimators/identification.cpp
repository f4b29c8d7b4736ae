#include "estimators/identification.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <numbers>
#include <stdexcept>

namespace gpsatt {
namespace {

// FFTW's planner is process-wide state: only fftw_execute may run on several threads at
// once, so making and destroying plans is serialised here (gpsatt paper identifies and draws
// runs side by side). The one lock stands for FFTW's own global state, not for ours.
std::mutex& fftw_planner_mutex() {
  static std::mutex m;
  return m;
}

// RAII for FFTW's aligned buffers and its plan.
struct FftwFree {
  void operator()(void* p) const { fftw_free(p); }
};
struct FftwPlanDestroy {
  void operator()(fftw_plan_s* p) const {
    const std::lock_guard lock(fftw_planner_mutex());
    fftw_destroy_plan(p);
  }
};

// Golden-section refinement of a one-dimensional cost on [lo, hi]: the middle of the last
// bracket. (A dozen lines; both fits below use it.)
template <class Cost>
double golden_section(Cost&& cost, double lo, double hi, int iterations = 100) {
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  double c1 = hi - g * (hi - lo), c2 = lo + g * (hi - lo);
  double f1 = cost(c1), f2 = cost(c2);
  for (int i = 0; i < iterations; ++i) {
    if (f1 < f2) {
      hi = c2, c2 = c1, f2 = f1;
      c1 = hi - g * (hi - lo);
      f1 = cost(c1);
    } else {
      lo = c1, c1 = c2, f1 = f2;
      c2 = lo + g * (hi - lo);
      f2 = cost(c2);
    }
  }
  return 0.5 * (lo + hi);
}

}  // namespace

PowerSpectrum welch_psd(std::span<const double> x, double T, int n) {
  if (n < 8 || static_cast<std::size_t>(n) > x.size()) {
    throw std::invalid_argument(
        "welch_psd: the segment must be at least 8 samples and fit the series");
  }
  std::unique_ptr<double, FftwFree> in(
      static_cast<double*>(fftw_malloc(sizeof(double) * static_cast<std::size_t>(n))));
  std::unique_ptr<fftw_complex, FftwFree> out(static_cast<fftw_complex*>(
      fftw_malloc(sizeof(fftw_complex) * static_cast<std::size_t>(n / 2 + 1))));
  std::unique_ptr<fftw_plan_s, FftwPlanDestroy> plan([&] {
    const std::lock_guard lock(fftw_planner_mutex());
    return fftw_plan_dft_r2c_1d(n, in.get(), out.get(), FFTW_ESTIMATE);
  }());
  std::vector<double> window(static_cast<std::size_t>(n));
  double window_power = 0.0;
  for (int i = 0; i < n; ++i) {
    window[static_cast<std::size_t>(i)] = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * i / n);
    window_power += window[static_cast<std::size_t>(i)] * window[static_cast<std::size_t>(i)];
  }
  PowerSpectrum psd;
  const int bins = n / 2;
  psd.density.assign(static_cast<std::size_t>(bins), 0.0);
  for (int k = 1; k <= bins; ++k) psd.frequency_hz.push_back(k / (n * T));
  for (std::size_t start = 0; start + static_cast<std::size_t>(n) <= x.size();
       start += static_cast<std::size_t>(n / 2)) {
    double mean = 0.0;
    for (int i = 0; i < n; ++i) mean += x[start + static_cast<std::size_t>(i)];
    mean /= n;
    for (int i = 0; i < n; ++i) {
      in.get()[i] =
          (x[start + static_cast<std::size_t>(i)] - mean) * window[static_cast<std::size_t>(i)];
    }
    fftw_execute(plan.get());
    for (int k = 1; k <= bins; ++k) {
      const double re = out.get()[k][0], im = out.get()[k][1];
      // One-sided: twice the two-sided density, except at Nyquist.
      const double scale = (k == n / 2 && n % 2 == 0 ? 1.0 : 2.0) * T / window_power;
      psd.density[static_cast<std::size_t>(k - 1)] += scale * (re * re + im * im);
    }
    ++psd.segments;
  }
  for (double& d : psd.density) d /= psd.segments;
  return psd;
}

double first_order_psd(double a, double b, double f, double T) {
  return 2.0 * T * b * b / (1.0 - 2.0 * a * std::cos(2.0 * std::numbers::pi * f * T) + a * a);
}

FirstOrderFit fit_first_order_psd(const PowerSpectrum& psd, double T, double max_frequency_hz) {
  std::vector<double> log_s, cosines;
  for (std::size_t k = 0; k < psd.frequency_hz.size(); ++k) {
    if (max_frequency_hz > 0.0 && psd.frequency_hz[k] > max_frequency_hz) break;
    if (psd.density[k] <= 0.0) continue;
    log_s.push_back(std::log(psd.density[k]));
    cosines.push_back(std::cos(2.0 * std::numbers::pi * psd.frequency_hz[k] * T));
  }
  if (log_s.size() < 3) throw std::invalid_argument("fit_first_order_psd: too few bins");
  // For a given a, the best log(2 T b²) is the mean residual: a one-dimensional search in a.
  const auto cost = [&](double a, double& log_scale) {
    double mean = 0.0;
    for (std::size_t k = 0; k < log_s.size(); ++k)
      mean += log_s[k] + std::log(1.0 - 2.0 * a * cosines[k] + a * a);
    mean /= static_cast<double>(log_s.size());
    double c = 0.0;
    for (std::size_t k = 0; k < log_s.size(); ++k) {
      const double r = log_s[k] + std::log(1.0 - 2.0 * a * cosines[k] + a * a) - mean;
      c += r * r;
    }
    log_scale = mean;
    return c;
  };
  // A coarse scan, then golden-section refinement about its best.
  double best_a = 0.0, best_cost = std::numeric_limits<double>::infinity(), scale = 0.0;
  // a = ±(1 − 10^−u), u in [0, 4]: fine near 1, where coloured multipath lives.
  for (int i = 0; i <= 8000; ++i) {
    const double u = (i % 4001) * 0.001;
    const double a = (i <= 4000 ? 1.0 : -1.0) * (1.0 - std::pow(10.0, -u));
    const double c = cost(a, scale);
    if (c < best_cost) {
      best_cost = c;
      best_a = a;
    }
  }
  const double span = std::max(0.01 * (1.0 - std::abs(best_a)), 1e-7);
  const double a_fit =
      golden_section([&](double a) { return cost(a, scale); }, std::max(best_a - span, -0.99999),
                     std::min(best_a + span, 0.99999));
  FirstOrderFit fit;
  fit.a = a_fit;
  cost(fit.a, scale);
  fit.b = std::sqrt(std::exp(scale) / (2.0 * T));
  fit.sigma = fit.b / std::sqrt(1.0 - fit.a * fit.a);
  return fit;
}

FirstOrderWhiteFit fit_first_order_plus_white_psd(const PowerSpectrum& psd, double T,
                                                  PsdMisfit misfit) {
  const std::size_t n = psd.frequency_hz.size();
  if (n < 4) throw std::invalid_argument("fit_first_order_plus_white_psd: too few bins");
  const auto shape = [&](double a, std::size_t k) {
    return 1.0 /
           (1.0 - 2.0 * a * std::cos(2.0 * std::numbers::pi * psd.frequency_hz[k] * T) + a * a);
  };
  double a_fit = 0.0, p = 0.0, q = 0.0;
  if (misfit == PsdMisfit::relative) {
    // Misfit (S_model − S) / S_ref with S_model = p·g(a) + q (p = 2T b², q = 2T w²): linear in
    // p, q. S_ref is the measured PSD in a first pass, then the first pass's model: weighting
    // by the noisy measurement itself favours the low bins and biases the powers low by ~3 %.
    std::vector<double> reference(psd.density);
    const auto solve = [&](double a, double& p_out, double& q_out) {
      double gg = 0.0, g1 = 0.0, oo = 0.0, gy = 0.0, oy = 0.0;
      for (std::size_t k = 0; k < n; ++k) {
        if (reference[k] <= 0.0) continue;
        const double g = shape(a, k) / reference[k], o = 1.0 / reference[k],
                     y = psd.density[k] / reference[k];
        gg += g * g;
        g1 += g * o;
        oo += o * o;
        gy += g * y;
        oy += o * y;
      }
      const double det = gg * oo - g1 * g1;
      p_out = std::max((gy * oo - oy * g1) / det, 0.0);
      q_out = std::max((oy * gg - gy * g1) / det, 0.0);
      double cost = 0.0;
      for (std::size_t k = 0; k < n; ++k) {
        if (reference[k] <= 0.0) continue;
        const double m = p_out * shape(a, k) + q_out;
        cost += (m - psd.density[k]) * (m - psd.density[k]) / (reference[k] * reference[k]);
      }
      return cost;
    };
    for (int pass = 0; pass < 2; ++pass) {
      double best_a = 0.0, best = std::numeric_limits<double>::infinity();
      for (int i = 0; i <= 4000; ++i) {
        const double a = 1.0 - std::pow(10.0, -i * 0.001);
        const double c = solve(a, p, q);
        if (c < best) {
          best = c;
          best_a = a;
        }
      }
      const double span = std::max(0.01 * (1.0 - best_a), 1e-7);
      a_fit = golden_section([&](double a) { return solve(a, p, q); }, std::max(best_a - span, 0.0),
                             std::min(best_a + span, 0.99999));
      solve(a_fit, p, q);
      for (std::size_t k = 0; k < n; ++k) reference[k] = p * shape(a_fit, k) + q;
    }
  } else {
    // log S_model = log p + log(g(a) + ρ), ρ = q / p: for given (a, ρ) the best log p is the
    // mean residual; ρ by golden section on log10 ρ inside a scan and refinement of a.
    std::vector<double> log_s(n), cosines(n), residual(n);
    for (std::size_t k = 0; k < n; ++k) {
      log_s[k] = std::log(std::max(psd.density[k], 1e-300));
      cosines[k] = std::cos(2.0 * std::numbers::pi * psd.frequency_hz[k] * T);
    }
    double best_log_p = 0.0;
    const auto cost = [&](double a, double log10_rho) {
      const double rho = std::pow(10.0, log10_rho);
      double mean = 0.0;
      for (std::size_t k = 0; k < n; ++k) {
        residual[k] = log_s[k] - std::log(1.0 / (1.0 - 2.0 * a * cosines[k] + a * a) + rho);
        mean += residual[k];
      }
      mean /= static_cast<double>(n);
      double c = 0.0;
      for (std::size_t k = 0; k < n; ++k) c += (residual[k] - mean) * (residual[k] - mean);
      best_log_p = mean;
      return c;
    };
    double log10_rho = 0.0;
    const auto profile = [&](double a) {
      log10_rho = golden_section([&](double l) { return cost(a, l); }, -8.0, 6.0, 40);
      return cost(a, log10_rho);
    };
    double best_a = 0.0, best = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= 100; ++i) {  // a = 1 − 10^−u, u in [0, 4]
      const double a = 1.0 - std::pow(10.0, -i * 0.04);
      const double c = profile(a);
      if (c < best) {
        best = c;
        best_a = a;
      }
    }
    const double span = std::max(0.1 * (1.0 - best_a), 1e-7);
    a_fit =
        golden_section(profile, std::max(best_a - span, 0.0), std::min(best_a + span, 0.99999), 40);
    profile(a_fit);
    p = std::exp(best_log_p);
    q = p * std::pow(10.0, log10_rho);
  }
  FirstOrderWhiteFit fit;
  fit.coloured.a = a_fit;
  fit.coloured.b = std::sqrt(p / (2.0 * T));
  fit.coloured.sigma = fit.coloured.b / std::sqrt(1.0 - a_fit * a_fit);
  fit.white_std = std::sqrt(q / (2.0 * T));
  return fit;
}

FirstOrderWhiteMlFit fit_first_order_plus_white_ml(std::span<const double> x,
                                                   const FirstOrderWhiteFit& start,
                                                   bool with_white) {
  const std::size_t n = x.size();
  if (n < 16) throw std::invalid_argument("fit_first_order_plus_white_ml: too few samples");
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(n);
  // −2 log L with b² = 1 and w² = ρ, the scale σ² (b² itself) concentrated out:
  // n log σ̂² + Σ log S̃ + n (1 + log 2π), σ̂² = Σ ν²/S̃ / n. The filter's variance settles
  // within a few correlation times; from then on its log is counted once for the rest.
  double scale = 1.0;
  const auto minus2ll = [&](double a, double rho) {
    double xhat = 0.0, P = 1.0 / (1.0 - a * a), sum_log_s = 0.0, sum_nu2_s = 0.0;
    double S = 1.0, K = 0.0;
    std::size_t k = 0;
    bool settled = false;
    for (; k < n && !settled; ++k) {
      S = P + rho;
      const double nu = (x[k] - mean) - xhat;
      sum_log_s += std::log(S);
      sum_nu2_s += nu * nu / S;
      K = P / S;
      xhat = a * (xhat + K * nu);
      const double P_next = a * a * P * (1.0 - K) + 1.0;
      settled = std::abs(P_next - P) <= 1e-15 * P;
      P = P_next;
    }
    if (k < n) {
      S = P + rho;
      K = P / S;
      sum_log_s += std::log(S) * static_cast<double>(n - k);
      for (; k < n; ++k) {
        const double nu = (x[k] - mean) - xhat;
        sum_nu2_s += nu * nu / S;
        xhat = a * (xhat + K * nu);
      }
    }
    scale = sum_nu2_s / static_cast<double>(n);
    const double nd = static_cast<double>(n);
    return nd * std::log(scale) + sum_log_s + nd * (1.0 + std::log(2.0 * std::numbers::pi));
  };
  // a = 1 − 10^−u; ρ = 10^l. The bracket in u is ±1 about the PSD fit's, so a ten-fold error
  // in the bandwidth is still found; l spans 14 decades (w ≪ b to w ≫ b).
  const double a0 = std::clamp(start.coloured.a, 0.0, 0.999999);
  const double u0 = -std::log10(1.0 - a0);
  double l_best = -30.0;
  const auto profile = [&](double u) {
    const double a = 1.0 - std::pow(10.0, -u);
    if (!with_white) return minus2ll(a, 0.0);
    l_best =
        golden_section([&](double l) { return minus2ll(a, std::pow(10.0, l)); }, -8.0, 6.0, 40);
    return minus2ll(a, std::pow(10.0, l_best));
  };
  const double u = golden_section(profile, std::max(u0 - 1.0, 0.0), std::min(u0 + 1.0, 6.0), 40);
  const double minus2 = profile(u);  // leaves l_best and scale at the optimum
  FirstOrderWhiteMlFit out;
  out.log_likelihood = -0.5 * minus2;
  out.fit.coloured.a = 1.0 - std::pow(10.0, -u);
  out.fit.coloured.b = std::sqrt(scale);
  out.fit.coloured.sigma =
      out.fit.coloured.b / std::sqrt(1.0 - out.fit.coloured.a * out.fit.coloured.a);
  out.fit.white_std = with_white ? std::sqrt(scale * std::pow(10.0, l_best)) : 0.0;
  return out;
}

FirstOrderFit fit_ar1(std::span<const double> x) {
  if (x.size() < 3) throw std::invalid_argument("fit_ar1: too few samples");
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  double c0 = 0.0, c1 = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    c0 += (x[k] - mean) * (x[k] - mean);
    if (k > 0) c1 += (x[k] - mean) * (x[k - 1] - mean);
  }
  FirstOrderFit fit;
  fit.a = c1 / c0;
  fit.sigma = std::sqrt(c0 / static_cast<double>(x.size() - 1));
  fit.b = fit.sigma * std::sqrt(std::max(1.0 - fit.a * fit.a, 0.0));
  return fit;
}

GeneratorEstimator generator_estimator_named(std::string_view name) {
  for (const auto& n : kGeneratorEstimatorNames)
    if (name == n.name) return n.value;
  throw std::invalid_argument("the estimator must be ml, psd_relative or psd_log, got '" +
                              std::string(name) + "'");
}

GeneratorIdentification identify_generator(std::span<const double> x, double T, int welch_segment,
                                           GeneratorEstimator estimator) {
  GeneratorIdentification g;
  g.psd = welch_psd(x, T, welch_segment);
  g.psd_log_first_order = fit_first_order_psd(g.psd, T);
  g.ar1_lag_one = fit_ar1(x);
  g.psd_relative_white = fit_first_order_plus_white_psd(g.psd, T, PsdMisfit::relative);
  g.psd_log_white = fit_first_order_plus_white_psd(g.psd, T, PsdMisfit::log);
  g.ml_white = fit_first_order_plus_white_ml(x, g.psd_relative_white);
  g.ml_first_order = fit_first_order_plus_white_ml(x, {g.ar1_lag_one, 0.0}, /*with_white=*/false);
  // BIC = −2 log L + k log n, k = 2 (a, b) or 3 (a, b, w).
  g.bic_difference = 2.0 * (g.ml_white.log_likelihood - g.ml_first_order.log_likelihood) -
                     std::log(static_cast<double>(x.size()));
  g.white = g.bic_difference > 0.0;
  switch (estimator) {
    case GeneratorEstimator::ml:
      g.top = g.white ? g.ml_white.fit : g.ml_first_order.fit;
      break;
    case GeneratorEstimator::psd_relative:
      g.top = g.white ? g.psd_relative_white : FirstOrderWhiteFit{g.psd_log_first_order, 0.0};
      break;
    case GeneratorEstimator::psd_log:
      g.top = g.white ? g.psd_log_white : FirstOrderWhiteFit{g.psd_log_first_order, 0.0};
      break;
  }
  return g;
}

FirstOrderFit rescale_frequency(const FirstOrderFit& fit, double factor) {
  FirstOrderFit out = fit;
  out.a = std::copysign(std::pow(std::abs(fit.a), factor), fit.a);
  out.b = fit.sigma * std::sqrt(1.0 - out.a * out.a);
  return out;
}

StationarityCheck stationarity(std::span<const double> x, double T, int samples_per_segment,
                               int fft_length) {
  StationarityCheck check;
  for (std::size_t start = 0; start + static_cast<std::size_t>(samples_per_segment) <= x.size();
       start += static_cast<std::size_t>(samples_per_segment)) {
    check.segments.push_back(
        welch_psd(x.subspan(start, static_cast<std::size_t>(samples_per_segment)), T, fft_length));
  }
  if (check.segments.size() < 2) return check;
  // Octave bands from the lowest bin up.
  const auto& f = check.segments.front().frequency_hz;
  for (double low = f.front(); low < f.back(); low *= 2.0) {
    double smallest = std::numeric_limits<double>::infinity(), largest = 0.0;
    for (const auto& segment : check.segments) {
      double sum = 0.0;
      int count = 0;
      for (std::size_t k = 0; k < f.size(); ++k) {
        if (f[k] >= low && f[k] < 2.0 * low) {
          sum += segment.density[k];
          ++count;
        }
      }
      if (count == 0) continue;
      smallest = std::min(smallest, sum / count);
      largest = std::max(largest, sum / count);
    }
    if (largest > 0.0 && smallest > 0.0) {
      check.max_band_spread_db =
          std::max(check.max_band_spread_db, 10.0 * std::log10(largest / smallest));
    }
  }
  return check;
}

}  // namespace gpsatt
