// The truth integration of the closed loop against independent closed forms:
//  - every integration path against the exact discretization (matrix exponential);
//  - a reference step against the sampled loop's analytic response (Sylvester's formula);
//  - the disturbance response against the loop's frequency response (phasors).
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <numbers>
#include <string>
#include <vector>

#include "sim/engine/closed_loop.hpp"
#include "sim/scenario/scenario_loader.hpp"

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// What the tests look at of each epoch (an EpochRecord also carries the GPS arrays).
struct Epoch {
  gpsatt::TimeNs t_ns;
  gpsatt::SingleAxisState truth;
  gpsatt::ReferenceSample reference;
  gpsatt::AttitudeEstimate feedback;
  double control_torque_nm;
};

struct Capture final : gpsatt::EpochObserver {
  std::vector<Epoch> epochs;
  void on_epoch(const gpsatt::EpochRecord& e) override {
    epochs.push_back({e.t_ns, e.truth, e.reference, e.feedback, e.control_torque_nm});
  }
};

std::vector<Epoch> run(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  const auto loaded = gpsatt::load_scenario_text(yaml, "<test>", overrides);
  Capture capture;
  gpsatt::run_closed_loop(loaded.scenario, 0, capture);
  return capture.epochs;
}

double max_theta_difference(const std::vector<Epoch>& a, const std::vector<Epoch>& b) {
  REQUIRE(a.size() == b.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    worst = std::max(worst, std::abs(a[i].truth.theta_rad - b[i].truth.theta_rad));
  }
  return worst;
}

// The paper's loop: noise on the feedback, the sinusoidal disturbance, 10,000 s.
const char* const kPaperLoop = "name: t\nseed: 3\nduration_s: 10000\n";

}  // namespace

TEST_CASE("every integration path agrees with the exact discretization over 10,000 s") {
  const auto exact = run(kPaperLoop, {"integrator.method=exact"});
  REQUIRE(exact.size() == 10001);
  // Default tolerances (rtol 1e-10, atol 1e-12): the foundation issue asks for 1e-9 rad.
  SECTION("CVODE Adams, deviation formulation (the default)") {
    const double d = max_theta_difference(run(kPaperLoop), exact);
    INFO("max |Δθ| = " << d << " rad");
    CHECK(d < 1e-9);
  }
  SECTION("CVODE Adams, restarted at every sample") {
    const double d =
        max_theta_difference(run(kPaperLoop, {"integrator.cvode_formulation=restart"}), exact);
    INFO("max |Δθ| = " << d << " rad");
    CHECK(d < 1e-9);
  }
  SECTION("CVODE BDF") {
    const double d = max_theta_difference(run(kPaperLoop, {"integrator.method=bdf"}), exact);
    INFO("max |Δθ| = " << d << " rad");
    CHECK(d < 1e-9);
  }
  SECTION("ARKODE ERK, one Verner 8(5,6) step per sample: 1e-10 rad") {
    const double d = max_theta_difference(run(kPaperLoop, {"integrator.method=erk"}), exact);
    INFO("max |Δθ| = " << d << " rad");
    CHECK(d < 1e-10);
  }
}

TEST_CASE("the default CVODE path agrees with the exact discretization over 24 h") {
  // Two disturbance phases: the deviation grows fastest at phase 0 and slowest at 90 deg.
  for (const char* phase : {"0", "90"}) {
    const std::vector<std::string> base = {"duration_s=86400",
                                           std::string("disturbances.0.phase_deg=") + phase};
    auto exact_overrides = base;
    exact_overrides.push_back("integrator.method=exact");
    const double d = max_theta_difference(run(kPaperLoop, base), run(kPaperLoop, exact_overrides));
    INFO("phase " << phase << " deg: max |Δθ| = " << d << " rad");
    CHECK(d < 1e-9);
  }
}

TEST_CASE("every disturbance, reference and feedback option integrates like the exact path") {
  // Constant and random-walk torques (held), a sinusoidal reference with its rate fed forward,
  // and either finite-difference rate feedback or a gyro with a torque limit that is reached.
  // (Finite differences and the limit together make the loop chatter on the limit, where it
  // amplifies any difference: that pair is a property of the loop, not of the integration.)
  const std::string yaml =
      "name: options\nseed: 9\nduration_s: 2000\n"
      "controller:\n"
      "  reference: {type: sinusoid, amplitude_deg: 2, frequency_hz: 0.002, phase_deg: 10}\n"
      "disturbances:\n  - {type: sinusoid, amplitude_nm: 0.01, frequency_hz: 0.05}\n"
      "  - {type: constant, torque_nm: 0.002}\n"
      "  - {type: random_walk, std_nm_per_sqrt_s: 1e-5}\n";
  for (const std::vector<std::string>& loop :
       {std::vector<std::string>{"controller.feedback.rate_source=finite_difference"},
        std::vector<std::string>{"controller.max_torque_nm=0.02"}}) {
    auto exact_overrides = loop;
    exact_overrides.push_back("integrator.method=exact");
    const auto exact = run(yaml, exact_overrides);
    int saturated = 0;
    for (const auto& e : exact) saturated += std::abs(e.control_torque_nm) == 0.02 ? 1 : 0;
    if (loop.front().starts_with("controller.max")) CHECK(saturated > 100);
    for (const char* path : {"integrator.method=adams", "integrator.cvode_formulation=restart",
                             "integrator.initial_step=previous", "integrator.method=erk"}) {
      auto overrides = loop;
      overrides.push_back(path);
      if (std::string(path).starts_with("integrator.initial")) {
        overrides.push_back("integrator.cvode_formulation=restart");
      }
      const double d = max_theta_difference(run(yaml, overrides), exact);
      INFO(loop.front() << ", " << path << ": max |Δθ| = " << d << " rad");
      CHECK(d < 1e-9);
    }
  }
}

TEST_CASE("a ramp reference is tracked after the slew") {
  // A type-1 loop (PD on a double integrator) with the rate fed forward follows a ramp with a
  // lag that vanishes once the ramp stops; 600 s later the slow pole (0.955/s) has decayed.
  const auto epochs =
      run("name: ramp\nseed: 1\nduration_s: 900\n"
          "controller: {reference: {type: ramp, rate_dps: 0.1, start_s: 10, stop_s: 110},"
          " feedback: {noise_std_deg: 0}}\ndisturbances: []\n");
  CHECK(std::abs(epochs.back().truth.theta_rad - 10.0 * kDeg) < 1e-9);
  CHECK(std::abs(epochs[60].reference.omega_rad_s - 0.1 * kDeg) < 1e-15);
}

TEST_CASE("a reference step gives the sampled loop's analytic response") {
  // No noise, no disturbance, rate from the gyro (= truth). The sampled loop is
  // x(k+1) = M x(k) + Γ kp r with M = Φ − Γ K, Φ = [1 T; 0 1], Γ = [T²/2J; T/J], K = [kp kd];
  // after the step at k0, x(k) = x_ss + M^(k−k0) (x(k0) − x_ss), x_ss = (r, 0), and M^n comes from
  // Sylvester's formula with M's two real eigenvalues.
  const double J = 200.0, kp = 10.0, kd = 226.0, T = 1.0, r = 1.0 * kDeg;
  const int k0 = 10;
  const std::string yaml =
      "name: step\nseed: 1\nduration_s: 300\n"
      "controller: {feedback: {noise_std_deg: 0}, reference: {type: step, final_deg: 1, time_s: "
      "10}}\n"
      "disturbances: []\n";
  const double m11 = 1 - kp * T * T / (2 * J), m12 = T - kd * T * T / (2 * J);
  const double m21 = -kp * T / J, m22 = 1 - kd * T / J;
  const double tr = m11 + m22, det = m11 * m22 - m12 * m21;
  const double l1 = (tr + std::sqrt(tr * tr - 4 * det)) / 2,
               l2 = (tr - std::sqrt(tr * tr - 4 * det)) / 2;
  const auto analytic_theta = [&](int k) {
    if (k <= k0) return 0.0;
    const int n = k - k0;
    const double p1 = std::pow(l1, n), p2 = std::pow(l2, n);
    // (M^n)_11 and (M^n)_12 applied to x(k0) − x_ss = (−r, 0).
    const double mn11 = (p1 * (m11 - l2) - p2 * (m11 - l1)) / (l1 - l2);
    return r + mn11 * (-r);
  };
  for (const char* method : {"exact", "adams", "erk"}) {
    const auto epochs = run(yaml, {std::string("integrator.method=") + method});
    double worst = 0.0;
    for (int k = 0; k <= 300; ++k) {
      worst = std::max(
          worst, std::abs(epochs[static_cast<std::size_t>(k)].truth.theta_rad - analytic_theta(k)));
    }
    INFO(method << ": max |θ − analytic| = " << worst << " rad");
    CHECK(worst < 1e-9);
  }
}

TEST_CASE("the disturbance response matches the loop's frequency response at 0.05 Hz") {
  // Only the disturbance d = a sin(Ω t). Over one interval the plant adds the phasor
  // W = (a/J) [∫(T−τ) e^{jΩτ} dτ, ∫ e^{jΩτ} dτ] to x, so in steady state
  // X = (e^{jΩT} I − M)^{-1} W and θ(k) = Im(X_θ e^{jΩ kT}).
  using C = std::complex<double>;
  const double J = 200.0, kp = 10.0, kd = 226.0, T = 1.0, a = 0.01;
  const double w = 2 * std::numbers::pi * 0.05;
  const C j(0.0, 1.0), e = std::exp(j * w * T);
  const C i0 = (e - 1.0) / (j * w);
  const C i1 = T * e / (j * w) - (e - 1.0) / ((j * w) * (j * w));
  const C w_theta = a / J * (T * i0 - i1), w_omega = a / J * i0;
  const double m11 = 1 - kp * T * T / (2 * J), m12 = T - kd * T * T / (2 * J);
  const double m21 = -kp * T / J, m22 = 1 - kd * T / J;
  // (e I − M)^{-1} W for the 2×2 case.
  const C d11 = e - m11, d12 = -m12, d21 = -m21, d22 = e - m22;
  const C x_theta = (d22 * w_theta - d12 * w_omega) / (d11 * d22 - d12 * d21);
  const double expected_amplitude = std::abs(x_theta);

  const std::string yaml =
      "name: freq\nseed: 1\nduration_s: 3000\ncontroller: {feedback: {noise_std_deg: 0}}\n";
  for (const char* method : {"adams", "exact"}) {
    const auto epochs = run(yaml, {std::string("integrator.method=") + method});
    // Fit over the last 100 periods (2000 samples, 20 per period): the slow pole has decayed
    // by 0.955^1000 ≈ 1e-20 by then. Over whole periods the fit is the discrete Fourier sum.
    double s = 0.0, c = 0.0;
    int n = 0;
    for (std::size_t k = 1001; k <= 3000; ++k, ++n) {
      const double t = static_cast<double>(k) * T;
      s += epochs[k].truth.theta_rad * std::sin(w * t);
      c += epochs[k].truth.theta_rad * std::cos(w * t);
    }
    const double amplitude = 2.0 / n * std::hypot(s, c);
    const double phase = std::atan2(2.0 / n * c, 2.0 / n * s);
    INFO(method << ": amplitude " << amplitude << " rad, frequency response "
                << expected_amplitude);
    // The requirement, 1 %; and what the 1e-9 rad agreement of the integration implies
    // for an amplitude of about 5e-4 rad: 2e-6 relative, 2e-6 rad of phase (1e-5 allowed).
    CHECK(std::abs(amplitude / expected_amplitude - 1.0) < 0.01);
    CHECK(std::abs(amplitude / expected_amplitude - 1.0) < 1e-5);
    CHECK(std::abs(std::remainder(phase - std::arg(x_theta), 2 * std::numbers::pi)) < 1e-5);
  }
}

TEST_CASE("the feedback noise has the configured sigma") {
  // 0.1 deg white noise over 10,001 samples: the standard error of σ is σ/√(2n) ≈ 0.7 %.
  const auto epochs = run("name: n\nseed: 11\nduration_s: 10000\n", {"integrator.method=exact"});
  double sum = 0.0, sum_sq = 0.0;
  for (const auto& e : epochs) {
    const double err = e.feedback.theta_rad - e.truth.theta_rad;
    sum += err;
    sum_sq += err * err;
  }
  const double n = static_cast<double>(epochs.size());
  const double sigma = std::sqrt((sum_sq - sum * sum / n) / (n - 1));
  CHECK(std::abs(sigma / (0.1 * kDeg) - 1.0) < 4.5 / std::sqrt(2 * n));
  CHECK(std::abs(sum / n) < 4.5 * 0.1 * kDeg / std::sqrt(n));
}

TEST_CASE("same seed, same run, and another seed, other noise") {
  const auto a = run(kPaperLoop, {"duration_s=200"});
  const auto b = run(kPaperLoop, {"duration_s=200"});
  const auto c = run(kPaperLoop, {"duration_s=200", "seed=4"});
  bool identical = true, differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    identical = identical && a[i].feedback.theta_rad == b[i].feedback.theta_rad &&
                a[i].truth.theta_rad == b[i].truth.theta_rad;
    differs = differs || a[i].feedback.theta_rad != c[i].feedback.theta_rad;
  }
  CHECK(identical);
  CHECK(differs);
}

TEST_CASE("epochs are integer multiples of the sample time, however long the run") {
  const auto epochs =
      run("name: t\nseed: 1\nduration_s: 5000\nsample_time_s: 0.1\n", {"integrator.method=exact"});
  REQUIRE(epochs.size() == 50001);
  CHECK(epochs.back().t_ns == 5000LL * 1'000'000'000LL);
  CHECK(epochs[12345].t_ns == 12345LL * 100'000'000LL);
}

TEST_CASE("a CVODE failure is reported with the simulated time") {
  const auto loaded = gpsatt::load_scenario_text(
      "name: f\nseed: 1\nduration_s: 100\n"
      "integrator: {cvode_formulation: restart, max_steps_per_sample: 2}\n",
      "<test>");
  Capture capture;
  try {
    gpsatt::run_closed_loop(loaded.scenario, 0, capture);
    FAIL("CVODE should have failed");
  } catch (const gpsatt::NumericalError& e) {
    CHECK(e.time_s() == 0.0);
    CHECK(std::string(e.what()).find("CVODE") != std::string::npos);
  }
}

TEST_CASE("the deviation formulation re-anchors when the state it handed out is changed") {
  gpsatt::SingleAxisPlant plant{200.0, {{0.01, 2 * std::numbers::pi * 0.05, 0.0}}};
  gpsatt::IntegratorConfig cvode;
  gpsatt::IntegratorConfig exact;
  exact.method = gpsatt::IntegratorConfig::Method::exact;
  const auto a = gpsatt::make_propagator(cvode, plant, 1'000'000'000);
  const auto b = gpsatt::make_propagator(exact, plant, 1'000'000'000);
  gpsatt::SingleAxisState xa{0.0, 0.0}, xb{0.0, 0.0};
  for (int k = 0; k < 50; ++k) {
    if (k == 20) xa = xb = {0.01, -0.001};  // a jump in the truth, as a test harness might do
    a->advance(xa, 0.02, k * 1'000'000'000LL, (k + 1) * 1'000'000'000LL);
    b->advance(xb, 0.02, k * 1'000'000'000LL, (k + 1) * 1'000'000'000LL);
  }
  CHECK(std::abs(xa.theta_rad - xb.theta_rad) < 1e-9);
  CHECK(std::abs(xa.omega_rad_s - xb.omega_rad_s) < 1e-10);
}
