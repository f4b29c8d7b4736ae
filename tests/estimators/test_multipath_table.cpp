// The look-up table technique: the zero-phase FIR, the table built from a direction-only
// error field, lookups, and the convergence bound against the exact Jacobian.
#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>
#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "estimators/gps_attitude.hpp"
#include "estimators/lut_builder.hpp"
#include "estimators/multipath_table.hpp"

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// A smooth direction-only error field, cycles: amplitude 0.03 (about 11 deg of phase).
double field(double az, double el) { return 0.03 * std::sin(3.0 * az) * std::cos(2.0 * el); }

// A 1 deg table holding scale × field at every cell centre (scale 0: a table of zeros).
std::shared_ptr<gpsatt::MultipathTable> field_table(double scale) {
  auto table = std::make_shared<gpsatt::MultipathTable>(1.0);
  for (int j = 0; j < table->elevation_cells(); ++j)
    for (int i = 0; i < table->azimuth_cells(); ++i)
      table->set(i, j, scale * field((i + 0.5) * kDeg, (j + 0.5 - 90.0) * kDeg), 100);
  return table;
}

// The first n of seven lines of sight (azimuth, elevation) in the reference frame.
std::vector<Eigen::Vector3d> sky(std::size_t n) {
  const std::pair<double, double> az_el[] = {{10, 60}, {100, 35}, {200, 20}, {290, 45},
                                             {45, 15}, {160, 75}, {250, 30}};
  std::vector<Eigen::Vector3d> los;
  for (std::size_t k = 0; k < n; ++k) {
    const auto [a, e] = az_el[k];
    los.emplace_back(std::cos(e * kDeg) * std::sin(a * kDeg),
                     std::cos(e * kDeg) * std::cos(a * kDeg), std::sin(e * kDeg));
  }
  return los;
}

// Exact phases b(θ)·s/λ plus extra(j) cycles for satellite j (PRN j + 1, one pass).
template <class Extra>
gpsatt::MeasurementRecord record(const std::vector<Eigen::Vector3d>& los,
                                 const gpsatt::GpsAttitudeConfig& c, double theta, Extra extra) {
  const Eigen::Vector3d b =
      gpsatt::body_from_reference(theta, c.mount).transpose() * c.baseline_body;
  gpsatt::MeasurementRecord r;
  for (std::size_t j = 0; j < los.size(); ++j) {
    auto& o = r.gps.observations[j];
    o.prn = static_cast<int>(j) + 1;
    o.pass = 1;
    o.line_of_sight = los[j];
    o.differential_phase_cycles = b.dot(los[j]) / gpsatt::kL1WavelengthM + extra(j);
  }
  r.gps.count = static_cast<int>(los.size());
  return r;
}

}  // namespace

TEST_CASE("the zero-phase FIR passes a tone in its pass band with no lag and unit gain") {
  // A 0.002 Hz tone at 1 Hz through the default low-pass (0.01 Hz, order 600, Hamming): the
  // kernel is symmetric, so the output is the input times the real gain H(f) — no lag. H is
  // computed independently from the taps; the output must be H·x to 1e-12.
  gpsatt::FirConfig fir;
  const auto taps = gpsatt::fir_lowpass(fir, 1.0);
  REQUIRE(taps.size() == 601);
  double sum = 0.0, gain = 0.0;
  const double f = 0.002;
  for (std::size_t k = 0; k < taps.size(); ++k) {
    sum += taps[k];
    gain += taps[k] * std::cos(kTwoPi * f * (static_cast<double>(k) - 300.0));
  }
  CHECK(std::abs(sum - 1.0) < 1e-12);
  CHECK(std::abs(gain - 1.0) < 0.01);  // well inside the pass band
  std::vector<double> x(5000), y(5000);
  for (std::size_t n = 0; n < x.size(); ++n)
    x[n] = std::sin(kTwoPi * f * static_cast<double>(n) + 0.3);
  gpsatt::zero_phase_filter(taps, x, y);
  double worst = 0.0;
  int valid = 0;
  for (std::size_t n = 0; n < x.size(); ++n) {
    if (std::isnan(y[n])) continue;
    ++valid;
    worst = std::max(worst, std::abs(y[n] - gain * x[n]));
  }
  CHECK(valid == 5000 - 600);
  CHECK(worst < 1e-12);
  // A tone well above the cut-off (0.05 Hz) is stopped (Hamming: below −50 dB).
  for (std::size_t n = 0; n < x.size(); ++n)
    x[n] = std::sin(kTwoPi * 0.05 * static_cast<double>(n));
  gpsatt::zero_phase_filter(taps, x, y);
  double largest = 0.0;
  for (double v : y)
    if (!std::isnan(v)) largest = std::max(largest, std::abs(v));
  CHECK(largest < 3e-3);
}

TEST_CASE("a table built from a direction-only field reproduces it within the cell averaging") {
  // Tracks sweep the sky slowly (0.002 deg/s: the field varies along a track far below the
  // FIR's cut-off, which passes it unchanged). Each cell's mean must equal the field at the
  // cell centre within the field's variation over half a cell's diagonal:
  // |∇f| · (√2/2) cell ≤ 0.03·√13 · 0.71 deg. (The noise is the FIR test's business.)
  gpsatt::LutBuilder builder(gpsatt::FirConfig{}, 1.0);
  for (int track = 0; track < 40; ++track) {
    std::vector<double> az, el, r;
    const double el0 = (10.0 + 1.9 * track) * kDeg;
    for (int n = 0; n < 60000; ++n) {
      const double a = (0.002 * n) * kDeg;
      const double e = el0 + 0.0003 * n * kDeg;
      az.push_back(a);
      el.push_back(e);
      r.push_back(field(a, e));
    }
    builder.add_pass(az, el, r);
  }
  const gpsatt::MultipathTable table = builder.build(1.0, 10);
  REQUIRE(table.filled_cells() > 1000);
  const double allowed = 0.03 * std::sqrt(13.0) * 0.5 * std::sqrt(2.0) * kDeg + 1e-6;
  double worst = 0.0;
  for (int j = 0; j < table.elevation_cells(); ++j) {
    for (int i = 0; i < table.azimuth_cells(); ++i) {
      if (!table.has(i, j)) continue;
      const double az = (i + 0.5) * kDeg, el = (j + 0.5 - 90.0) * kDeg;
      worst = std::max(worst, std::abs(table.value(i, j) - field(az, el)));
    }
  }
  CHECK(worst < allowed);
  // A lookup between centres interpolates; nearest returns the cell's own value.
  const double az = 100.3 * kDeg, el = 40.6 * kDeg;
  const auto near = table.lookup(az, el, gpsatt::LutInterpolation::nearest);
  const auto bil = table.lookup(az, el, gpsatt::LutInterpolation::bilinear);
  REQUIRE(near.found);
  REQUIRE(bil.found);
  CHECK(near.value_cycles == table.value(100, 130));
  CHECK(std::abs(bil.value_cycles - field(az, el)) < allowed);
  // An empty direction finds nothing.
  CHECK_FALSE(table.lookup(0.0, -80.0 * kDeg, gpsatt::LutInterpolation::bilinear).found);
}

TEST_CASE("the convergence bound holds against the Jacobian of f by finite differences") {
  // f(Δφ): the corrections looked up (bilinear) at the LS attitude of Δφ, one pass. Its
  // Jacobian by central differences; its eigenvalues must not exceed the on-line bound in
  // magnitude, and the largest must equal gᵀk (the solver's rank-one eigenvalue) within 1 %:
  // the bilinear surface's gradient jumps at cell edges, which central differences of 1e-6
  // cycles straddle in places.
  const auto table = field_table(4.0);
  const std::vector<Eigen::Vector3d> los = sky(7);
  for (bool with_bias : {false, true}) {
    gpsatt::GpsAttitudeConfig c;
    c.mount.heading_rad = 30 * kDeg;
    c.estimate_line_bias = with_bias;
    c.lut.table = table;
    c.lut.iterate = false;
    const double theta = 3.0 * kDeg;
    const auto phases = [&](int perturbed, double eps) {
      return record(los, c, theta, [&](std::size_t j) {
        return 0.01 * static_cast<double>(j) + (static_cast<int>(j) == perturbed ? eps : 0.0);
      });
    };
    const int n = static_cast<int>(los.size());
    gpsatt::GpsAttitudeSolver base_solver(c);
    const auto base = base_solver.update(phases(-1, 0.0));
    REQUIRE(base.valid);
    REQUIRE(base.lut_corrected == n);
    Eigen::MatrixXd jac(n, n);
    const double eps = 1e-6;
    for (int k = 0; k < n; ++k) {
      gpsatt::GpsAttitudeSolver plus(c), minus(c);
      const auto& p = plus.update(phases(k, eps));
      const auto& m = minus.update(phases(k, -eps));
      REQUIRE(p.valid);
      REQUIRE(m.valid);
      for (int i = 0; i < n; ++i) {
        jac(i, k) = (p.lut_correction_cycles[static_cast<std::size_t>(i)] -
                     m.lut_correction_cycles[static_cast<std::size_t>(i)]) /
                    (2.0 * eps);
      }
    }
    const Eigen::VectorXcd eigen = jac.eigenvalues();
    double largest = 0.0;
    for (int i = 0; i < n; ++i) largest = std::max(largest, std::abs(eigen(i)));
    INFO("bias " << with_bias << ": largest " << largest << ", bound " << base.lut_bound << ", gᵀk "
                 << base.lut_eigenvalue);
    CHECK(largest > 1e-3);  // the case is not trivial
    CHECK(largest <= base.lut_bound * (1.0 + 1e-6));
    CHECK(std::abs(largest - std::abs(base.lut_eigenvalue)) < 0.01 * largest);
  }
}

TEST_CASE("the iteration reaches the fixed point where the bound is below 1, one pass above") {
  // The converged attitude θ* must satisfy θ* = θ_LS(Δφ − c(θ*)): one pass with the lookup at
  // θ* taken as the known attitude returns θ* again (to the tolerance / (1 − |gᵀk|)). With the
  // field scaled up until the bound exceeds 1, the software makes one pass and says so.
  const std::vector<Eigen::Vector3d> los = sky(6);
  for (double scale : {4.0, 400.0}) {
    gpsatt::GpsAttitudeConfig c;
    c.lut.table = field_table(scale);
    c.lut.tolerance_rad = 1e-10;
    c.lut.max_iterations = 100;
    const auto r = record(los, c, -2.0 * kDeg, [](std::size_t) { return 0.02; });
    gpsatt::GpsAttitudeSolver solver(c);
    const auto sol = solver.update(r);
    REQUIRE(sol.valid);
    INFO("scale " << scale << ": bound " << sol.lut_bound << ", gᵀk " << sol.lut_eigenvalue
                  << ", passes " << sol.lut_iterations);
    if (scale < 100.0) {
      REQUIRE(sol.lut_bound < 1.0);
      CHECK(sol.lut_iterated);
      gpsatt::GpsAttitudeConfig at_fixed_point = c;
      at_fixed_point.lut.lookup_at_known_attitude = true;
      at_fixed_point.survey_theta_rad = sol.theta_rad;
      gpsatt::GpsAttitudeSolver check(at_fixed_point);
      const auto again = check.update(r);
      REQUIRE(again.valid);
      CHECK(std::abs(again.theta_rad - sol.theta_rad) <
            1e-10 / (1.0 - std::abs(sol.lut_eigenvalue)) + 1e-12);
    } else {
      REQUIRE(sol.lut_bound >= 1.0);
      CHECK_FALSE(sol.lut_iterated);
      CHECK(sol.lut_iterations == 1);
      // Iterating by hand (each pass's lookup at the previous pass's attitude) does not
      // settle where |gᵀk| exceeds 1: the steps do not shrink below the tolerance.
      REQUIRE(std::abs(sol.lut_eigenvalue) > 1.0);
      double at = sol.theta_rad, last_step = 0.0;
      gpsatt::GpsAttitudeConfig by_hand = c;
      by_hand.lut.lookup_at_known_attitude = true;
      for (int k = 0; k < 20; ++k) {
        by_hand.survey_theta_rad = at;
        gpsatt::GpsAttitudeSolver pass(by_hand);
        const auto next = pass.update(r);
        REQUIRE(next.valid);
        last_step = std::abs(next.theta_rad - at);
        at = next.theta_rad;
      }
      CHECK(last_step > 1e-6);
    }
  }
}

TEST_CASE("lookups near empty cells keep a bounded gradient, and grids must divide the sphere") {
  // Two diagonal corners filled, 0 and 0.05 cycles: near the empty corners the renormalised
  // value is finite, and the gradient must stay within the largest edge difference over a
  // cell (no edge holds two values here, so zero), not grow as 1/distance.
  gpsatt::MultipathTable t(1.0);
  t.set(10, 100, 0.0, 20);
  t.set(11, 101, 0.05, 20);
  const double cell_rad = kDeg;
  for (double eps : {1e-2, 1e-4, 1e-6, 1e-8}) {
    const auto v = t.lookup((10.5 + 1.0 - eps) * kDeg, (100.5 - 90.0 + eps) * kDeg,
                            gpsatt::LutInterpolation::bilinear);
    REQUIRE(v.found);
    CHECK(std::abs(v.d_azimuth) <= 0.05 / cell_rad);
    CHECK(std::abs(v.d_elevation) <= 0.05 / cell_rad);
  }
  // An edge with both ends filled gives its own difference.
  t.set(11, 100, 0.02, 20);
  const auto e =
      t.lookup(10.9 * kDeg, (100.5 - 90.0 + 1e-6) * kDeg, gpsatt::LutInterpolation::bilinear);
  CHECK(std::abs(e.d_azimuth - 0.02 / cell_rad) < 1e-9 / cell_rad + 1e-6 * 0.05 / cell_rad);
  CHECK_THROWS(gpsatt::MultipathTable(7.0));   // 180/7 is not whole: a short last cell
  CHECK_THROWS(gpsatt::MultipathTable(0.01));  // 6.5e8 cells
  CHECK_NOTHROW(gpsatt::MultipathTable(1.5));
}

TEST_CASE("compensation keeps the line bias the first solution estimated") {
  // With a table of zeros the compensated solution must be the uncompensated one: θ and the
  // bias estimate (the first solution's part and the pass's) alike.
  gpsatt::GpsAttitudeConfig plain;
  plain.estimate_line_bias = true;
  gpsatt::GpsAttitudeConfig with_table = plain;
  with_table.lut.table = field_table(0.0);
  const auto r = record(sky(6), plain, 1.0 * kDeg, [](std::size_t j) {
    return 0.07 + 0.01 * std::sin(static_cast<double>(j));
  });
  gpsatt::GpsAttitudeSolver a(plain), c(with_table);
  const auto sa = a.update(r);
  const auto sc = c.update(r);
  REQUIRE(sa.valid);
  REQUIRE(sc.valid);
  CHECK(std::abs(sa.line_bias_cycles - 0.07) < 0.02);
  CHECK(std::abs(sc.line_bias_cycles - sa.line_bias_cycles) < 1e-12);
  CHECK(std::abs(sc.theta_rad - sa.theta_rad) < 1e-12);
}
