#include "sim/studies/tune.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <vector>

#include "sim/engine/closed_loop.hpp"
#include "sim/engine/filter_scores.hpp"
#include "sim/io/output_files.hpp"
#include "sim/io/statistics.hpp"
#include "sim/scenario/keys.hpp"

namespace gpsatt {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Golden-section search on ln q, one evaluation per step, so that several run side by side.
class GoldenSearch {
 public:
  GoldenSearch(double lo, double hi) : a_(std::log(lo)), b_(std::log(hi)) {
    c_ = b_ - kRatio * (b_ - a_);
    d_ = a_ + kRatio * (b_ - a_);
  }
  double candidate() const { return std::exp(phase_ == 0 ? c_ : phase_ == 1 ? d_ : next_); }
  void report(double cost) {
    if (phase_ == 0) {
      fc_ = cost;
      phase_ = 1;
      return;
    }
    if (phase_ == 1) {
      fd_ = cost;
      phase_ = 2;
    } else if (next_is_c_) {
      fc_ = cost;
    } else {
      fd_ = cost;
    }
    if (fc_ < fd_) {
      b_ = d_, d_ = c_, fd_ = fc_;
      c_ = b_ - kRatio * (b_ - a_);
      next_ = c_, next_is_c_ = true;
    } else {
      a_ = c_, c_ = d_, fc_ = fd_;
      d_ = a_ + kRatio * (b_ - a_);
      next_ = d_, next_is_c_ = false;
    }
  }
  double best() const { return std::exp(0.5 * (a_ + b_)); }

 private:
  static constexpr double kRatio = 0.6180339887498949;
  double a_, b_, c_, d_, fc_ = 0.0, fd_ = 0.0, next_ = 0.0;
  int phase_ = 0;
  bool next_is_c_ = true;
};

struct Range {
  double lo, hi;
};
Range search_range(const AttitudeFilterConfig& c) {
  return is_dynamical(c.type) ? Range{1e-8, 1e-1} : Range{1e-7 * kDeg, 1.0 * kDeg};
}

// One run with these process noises, scored as summary.json scores it.
FilterScores evaluate(Scenario scenario, const std::vector<double>& q) {
  for (std::size_t i = 0; i < q.size(); ++i) scenario.estimators[i].process_noise() = q[i];
  FilterScores e(scenario);
  run_closed_loop(scenario, scenario.run_index, e);
  return e;
}

}  // namespace

std::string tune_scenario(const LoadedScenario& loaded, TuningProtocol protocol,
                          const std::filesystem::path& out_dir) {
  const Scenario& s = loaded.scenario;
  if (s.estimators.empty()) throw InputError("tune: the scenario has no estimators");
  if (s.feedback.estimator >= 0) {
    throw InputError(
        "tune: controller.feedback.source names an estimator, so the filters act on "
        "the loop and cannot be tuned side by side; tune with the sensor feedback");
  }
  const std::size_t n = s.estimators.size();
  std::vector<double> q(n);
  for (std::size_t i = 0; i < n; ++i) q[i] = s.estimators[i].process_noise();
  constexpr int kSteps = 40;
  if (protocol == TuningProtocol::paper) {
    // One bisection (on ln q) per variant, driven by its simple filter's paper figure.
    for (bool dyn : {false, true}) {
      int driver = -1;
      for (std::size_t i = 0; i < n; ++i) {
        if (is_dynamical(s.estimators[i].type) == dyn && !is_multipath(s.estimators[i].type) &&
            s.estimators[i].paper_sigma_deg > 0.0) {
          driver = static_cast<int>(i);
        }
      }
      if (driver < 0) continue;
      const Range r = search_range(s.estimators[static_cast<std::size_t>(driver)]);
      double lo = std::log(r.lo), hi = std::log(r.hi);
      for (int step = 0; step < kSteps; ++step) {
        const double mid = 0.5 * (lo + hi);
        for (std::size_t i = 0; i < n; ++i) {
          if (is_dynamical(s.estimators[i].type) == dyn) q[i] = std::exp(mid);
        }
        const FilterScores e = evaluate(s, q);
        // More process noise, less smoothing: the error grows with q.
        (e[static_cast<std::size_t>(driver)].error_deg.sigma() <
                 s.estimators[static_cast<std::size_t>(driver)].paper_sigma_deg
             ? lo
             : hi) = mid;
      }
      for (std::size_t i = 0; i < n; ++i) {
        if (is_dynamical(s.estimators[i].type) == dyn) q[i] = std::exp(0.5 * (lo + hi));
      }
    }
  } else {
    std::vector<GoldenSearch> searches;
    for (const auto& c : s.estimators)
      searches.emplace_back(search_range(c).lo, search_range(c).hi);
    for (int step = 0; step < kSteps; ++step) {
      for (std::size_t i = 0; i < n; ++i) q[i] = searches[i].candidate();
      const FilterScores e = evaluate(s, q);
      for (std::size_t i = 0; i < n; ++i) {
        searches[i].report(protocol == TuningProtocol::best_each ? e[i].error_deg.sigma()
                                                                 : -e[i].log_likelihood);
      }
    }
    for (std::size_t i = 0; i < n; ++i) q[i] = searches[i].best();
  }
  const FilterScores final_run = evaluate(s, q);

  const char* name = protocol == TuningProtocol::paper       ? "paper"
                     : protocol == TuningProtocol::best_each ? "best_each"
                                                             : "from_data";
  std::ostringstream table, yaml;
  char line[256];
  std::snprintf(line, sizeof line, "tuning protocol '%s' on '%s' (seed %llu, %g s):\n", name,
                s.name.c_str(), static_cast<unsigned long long>(s.seed), s.duration_s());
  table << line;
  std::snprintf(line, sizeof line, "  %-16s %-20s %14s %12s %10s %14s\n", "estimator", "type",
                "process noise", "sigma_deg", "paper", "innovation LL");
  table << line;
  yaml << "# Tuned by gpsatt tune --protocol " << name << " on " << s.name << " (seed " << s.seed
       << ", " << s.duration_s() << " s).\nestimators:\n";
  for (std::size_t i = 0; i < n; ++i) {
    const auto& c = s.estimators[i];
    // The key and its unit, as the scenario gives them (the key table's).
    const KeySpec& key = process_noise_key(c.type);
    const double shown = q[i] / key.scale;
    std::snprintf(
        line, sizeof line, "  %-16s %-20s %11.4g %-2s %12.4f %10s %14.1f\n", c.name.c_str(),
        to_string(c.type), shown, is_dynamical(c.type) ? "Nm" : "deg",
        final_run[i].error_deg.sigma(),
        c.paper_sigma_deg > 0.0 ? std::to_string(c.paper_sigma_deg).substr(0, 4).c_str() : "-",
        final_run[i].log_likelihood);
    table << line;
    yaml << "  - {name: " << c.name << ", " << key.name() << ": " << format_double(shown)
         << ", sigma_deg: " << format_double(final_run[i].error_deg.sigma()) << "}\n";
  }
  OutputFolder folder(out_dir);
  write_file_atomically(out_dir, "tuned.yaml", yaml.str());
  folder.keep();
  table << "wrote " << out_dir.string() << "/tuned.yaml\n";
  return table.str();
}

}  // namespace gpsatt
