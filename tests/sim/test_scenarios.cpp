// The shipped scenarios run, each against an independent figure: step_response.yaml against the
// sampled loop's closed form, paper_closed_loop.yaml against the loop's noise and disturbance
// response in closed form, and the loop's memory over 30 simulated days.
// (lut_leo.yaml: test_lut_loop.cpp; snr_leo.yaml and snr_facility.yaml: test_snr_loop.cpp.)
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "run_summary.hpp"
#include "sim/engine/closed_loop.hpp"
#include "sim/scenario/scenario_loader.hpp"

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
const std::string kScenarios = std::string(GPSATT_SOURCE_DIR) + "/scenarios/";

// The sampled PD loop x(k+1) = M x(k) + Γ u(k) with u = −K x + kp r (torque held over T):
// Φ = [1 T; 0 1], Γ = [T²/2J; T/J], K = [kp kd], M = Φ − Γ K.
struct SampledLoop {
  double m11, m12, m21, m22, g1, g2;
  SampledLoop(double J, double kp, double kd, double T)
      : m11(1 - kp * T * T / (2 * J)),
        m12(T - kd * T * T / (2 * J)),
        m21(-kp * T / J),
        m22(1 - kd * T / J),
        g1(T * T / (2 * J)),
        g2(T / J) {}
  // M's eigenvalues (real for these gains).
  double l1() const {
    const double tr = m11 + m22, det = m11 * m22 - m12 * m21;
    return (tr + std::sqrt(tr * tr - 4 * det)) / 2;
  }
  double l2() const { return m11 + m22 - l1(); }
};

}  // namespace

TEST_CASE("step_response.yaml: the sampled loop's closed-form step, its overshoot and settling") {
  // The scenario's loop (J, kp, kd, T and the step read from it): after the step at k0,
  // θ(k) = r + (M^n)_11 (θ(k0) − r), n = k − k0, with M^n from Sylvester's formula on M's real
  // eigenvalues. The scenario's comment says: one pole at −0.11 (θ alternates slightly), the
  // slow one at 0.955 (time constant about 22 s). From the closed form, the overshoot (largest
  // θ − r after the step, 0 when there is none) and the 2 % settling time (the first epoch
  // after which |θ − r| stays below 2 % of the step), which the run must reproduce.
  const auto loaded = gpsatt::load_scenario_file(kScenarios + "step_response.yaml", {});
  const gpsatt::Scenario& s = loaded.scenario;
  REQUIRE(s.reference.kind == gpsatt::ReferenceParams::Kind::step);
  REQUIRE(s.disturbances.sinusoids.empty());
  REQUIRE(s.feedback.sensor.noise_std_rad == 0.0);
  const double T = s.sample_time_s();
  const SampledLoop loop(s.inertia_kgm2, s.controller.kp_nm_per_rad, s.controller.kd_nms_per_rad,
                         T);
  const double l1 = loop.l1(), l2 = loop.l2();
  CHECK(l1 == Approx(0.955).margin(5e-4));
  CHECK(l2 == Approx(-0.11).margin(5e-3));
  CHECK(-T / std::log(l1) == Approx(22.0).margin(0.5));
  const double r0 = s.reference.value_rad, r = s.reference.final_rad;
  const int k0 = static_cast<int>(std::lround(s.reference.time_s / T));
  const auto analytic = [&](int k) {
    if (k <= k0) return r0;
    const int n = k - k0;
    const double p1 = std::pow(l1, n), p2 = std::pow(l2, n);
    const double mn11 = (p1 * (loop.m11 - l2) - p2 * (loop.m11 - l1)) / (l1 - l2);
    return r + mn11 * (r0 - r);
  };
  struct Capture final : gpsatt::EpochObserver {
    std::vector<double> theta;
    void on_epoch(const gpsatt::EpochRecord& e) override { theta.push_back(e.truth.theta_rad); }
  } run;
  gpsatt::run_closed_loop(s, 0, run);
  const int last = static_cast<int>(s.epochs());
  REQUIRE(run.theta.size() == static_cast<std::size_t>(last) + 1);
  const auto overshoot_and_settling = [&](const auto& theta) {
    double overshoot = 0.0;
    int settled = k0;
    for (int k = k0; k <= last; ++k) {
      overshoot = std::max(overshoot, (theta(k) - r) / (r - r0));
      if (std::abs(theta(k) - r) >= 0.02 * std::abs(r - r0)) settled = k + 1;
    }
    return std::pair<double, int>{overshoot, settled};
  };
  double worst = 0.0;
  for (int k = 0; k <= last; ++k) {
    worst = std::max(worst, std::abs(run.theta[static_cast<std::size_t>(k)] - analytic(k)));
  }
  const auto [overshoot, settled] =
      overshoot_and_settling([&](int k) { return run.theta[static_cast<std::size_t>(k)]; });
  const auto [overshoot_cf, settled_cf] = overshoot_and_settling(analytic);
  INFO("max |θ − closed form| " << worst << " rad; overshoot " << overshoot << " (closed form "
                                << overshoot_cf << "), 2 % settling at k = " << settled
                                << " (closed form " << settled_cf << ")");
  CHECK(worst < 1e-9);  // the integration's tolerance (test_closed_loop_truth.cpp)
  CHECK(std::abs(overshoot - overshoot_cf) < 1e-9 / std::abs(r - r0));
  CHECK(settled == settled_cf);
  // And the figures themselves: no overshoot (the fast pole's alternation stays below the slow
  // approach), settled about ln(0.02) / ln(0.955) = 85 samples after the step, and at the end
  // of the run 0.955^290 = 1.6e-6 of the step left.
  CHECK(overshoot_cf == 0.0);
  CHECK(settled_cf > k0 + 80);
  CHECK(settled_cf < k0 + 90);
  CHECK(std::abs(run.theta.back() - r) < 2 * std::pow(l1, last - k0) * std::abs(r - r0));
}

TEST_CASE("paper_closed_loop.yaml: the pointing error is the loop's closed-form response") {
  // Six hours of the 24 h scenario, seed 1. The pointing error θ − θ_ref is the sampled PD
  // loop's response to the white feedback noise σ_n (entering as u = −kp n) plus its response
  // to the disturbance a sin(Ω t). The first's variance is P_11 of the discrete Lyapunov
  // equation P = M P Mᵀ + Γ Γᵀ (kp σ_n)²; the second is a sinusoid of amplitude |X_θ|,
  // X = (e^{jΩT} I − M)^{-1} W with W the interval's phasor (as in test_closed_loop_truth.cpp),
  // variance |X_θ|²/2. Here √(0.01504² + 0.00828²/2) = 0.01614 deg. Measured over 20 seeds ×
  // 6 h (`gpsatt run scenarios/paper_closed_loop.yaml --seed N --set duration_s=21600`,
  // N = 1 … 20): 0.01609 deg, sd 0.00028 (seed 1: 0.01596); asserted against the closed form
  // within ±4 sd. The feedback error is the 0.1 deg white noise, within 4.5 standard errors
  // σ/√(2n) of its sample size.
  const auto loaded = gpsatt::load_scenario_file(kScenarios + "paper_closed_loop.yaml", {});
  const gpsatt::Scenario& sc = loaded.scenario;
  REQUIRE(sc.disturbances.sinusoids.size() == 1);
  const double T = sc.sample_time_s(), J = sc.inertia_kgm2, kp = sc.controller.kp_nm_per_rad;
  const SampledLoop m(J, kp, sc.controller.kd_nms_per_rad, T);
  const double sn = sc.feedback.sensor.noise_std_rad;
  double p11 = 0, p12 = 0, p22 = 0;
  for (int i = 0; i < 20000; ++i) {  // the slow pole 0.955: converged to rounding long before
    const double a11 = m.m11 * p11 + m.m12 * p12, a12 = m.m11 * p12 + m.m12 * p22;
    const double a21 = m.m21 * p11 + m.m22 * p12, a22 = m.m21 * p12 + m.m22 * p22;
    const double q = kp * kp * sn * sn;
    const double n11 = a11 * m.m11 + a12 * m.m12 + m.g1 * m.g1 * q;
    const double n12 = a11 * m.m21 + a12 * m.m22 + m.g1 * m.g2 * q;
    const double n22 = a21 * m.m21 + a22 * m.m22 + m.g2 * m.g2 * q;
    p11 = n11, p12 = n12, p22 = n22;
  }
  using C = std::complex<double>;
  const double a = sc.disturbances.sinusoids[0].amplitude_nm;
  const double w = sc.disturbances.sinusoids[0].angular_frequency_rad_s;
  const C j(0.0, 1.0), e = std::exp(j * w * T);
  const C i0 = (e - 1.0) / (j * w);
  const C i1 = T * e / (j * w) - (e - 1.0) / ((j * w) * (j * w));
  const C w_theta = a / J * (T * i0 - i1), w_omega = a / J * i0;
  const C d11 = e - m.m11, d12 = -m.m12, d21 = -m.m21, d22 = e - m.m22;
  const double amplitude = std::abs((d22 * w_theta - d12 * w_omega) / (d11 * d22 - d12 * d21));
  const double closed_form = std::sqrt(p11 + amplitude * amplitude / 2) / kDeg;
  CHECK(closed_form == Approx(0.01614).margin(5e-5));

  const auto s = gpsatt::test::summary_of_file(kScenarios + "paper_closed_loop.yaml",
                                               {"duration_s=21600", "output.timeseries=false"});
  const double pointing = s["truth"]["pointing_error"]["sigma_deg"].get<double>();
  const double feedback = s["metrics"]["feedback"]["sigma_deg"].get<double>();
  const double n = s["metrics"]["feedback"]["samples"].get<double>();
  INFO("pointing σ " << pointing << " deg (closed form " << closed_form << "), feedback σ "
                     << feedback << " deg over " << n << " samples");
  CHECK(std::abs(pointing - closed_form) < 4 * 0.00028);
  CHECK(std::abs(feedback / (sn / kDeg) - 1.0) < 4.5 / std::sqrt(2 * n));
}

TEST_CASE("long runs in bounded memory: 30 days of the paper's loop, 2 with the GPS chain") {
  // tests/ROBUSTNESS.md (long runs): statistics accumulate online, so memory does not grow
  // with the duration (measured there with /usr/bin/time -v: 8.4 MB for 1 day, 8.3 MB for 30).
  // Here the loop itself, on the exact integrator (6 ms a day) with no output: the resident
  // set at the end of the last day against that after day 1, read from /proc/self/statm. Any
  // growth per epoch shows: 8 bytes an epoch would be 20 MB over 30 days. Measured: not a page
  // more in either run.
  struct Resident final : gpsatt::EpochObserver {
    std::vector<double> mb;  // at the end of each day
    std::int64_t epoch = 0;
    static double resident_mb() {
      std::ifstream statm("/proc/self/statm");
      long size = 0, resident = 0;
      statm >> size >> resident;
      return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / 1e6;
    }
    void on_epoch(const gpsatt::EpochRecord&) override {
      if (++epoch % 86400 == 0) mb.push_back(resident_mb());
    }
  };
  // Resident memory at each day's end of a run with its outputs off.
  const auto daily = [](const std::string& scenario, int days) {
    Resident resident;
    const auto loaded = gpsatt::load_scenario_file(
        kScenarios + scenario, {"duration_s=" + std::to_string(86400 * days),
                                "integrator.method=exact", "output.timeseries=false"});
    gpsatt::run_closed_loop(loaded.scenario, 0, resident);
    REQUIRE(resident.mb.size() == static_cast<std::size_t>(days));
    INFO(scenario << ": resident after day 1 " << resident.mb.front() << " MB, after day " << days
                  << " " << resident.mb.back() << " MB");
    CHECK(resident.mb.front() > 0.0);
    return resident.mb.back() - resident.mb.front();
  };
  SECTION("the paper's loop, 30 days") { CHECK(daily("paper_closed_loop.yaml", 30) < 1.0); }
  SECTION("the LEO loop with the GPS chain and the four filters, 2 days") {
    // 0.3 s a day: two days, where 8 bytes an epoch would be 0.7 MB
    // between the ends of day 1 and day 2.
    CHECK(daily("leo_filters.yaml", 2) < 0.5);
  }
}
