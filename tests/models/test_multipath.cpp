// Multipath generators against closed forms and their design statistics.
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "models/antenna.hpp"
#include "models/gps/almanac.hpp"
#include "models/measurement_record.hpp"
#include "models/multipath.hpp"

using Catch::Matchers::WithinAbs;

TEST_CASE("a ground plane gives the two-ray extra path 2 h sin(el)") {
  gpsatt::PlaneReflector ground;  // z = 0, normal up, 20 m × 20 m
  ground.half_u_m = ground.half_v_m = 10.0;
  const Eigen::Vector3d antenna(0.3, -0.2, 1.3);
  for (double el_deg : {5.0, 20.0, 45.0, 80.0}) {
    const double el = el_deg * std::numbers::pi / 180.0, az = 0.7;
    const Eigen::Vector3d s(std::cos(el) * std::sin(az), std::cos(el) * std::cos(az), std::sin(el));
    const auto ray = gpsatt::plane_reflection(ground, antenna, s);
    REQUIRE(ray.exists == (1.3 / std::tan(el) < 9.5));  // specular point on the plane
    if (!ray.exists) continue;
    CHECK_THAT(ray.extra_path_m, WithinAbs(2.0 * 1.3 * std::sin(el), 1e-12));
    // The reflected ray arrives from below at the same elevation, mirrored.
    CHECK_THAT(ray.arrival.z(), WithinAbs(-std::sin(el), 1e-12));
  }
  // A satellite behind the plane (n·s < 0) or an antenna under it: no reflection.
  CHECK_FALSE(gpsatt::plane_reflection(ground, antenna, Eigen::Vector3d(0, 0.6, -0.8)).exists);
  CHECK_FALSE(
      gpsatt::plane_reflection(ground, Eigen::Vector3d(0, 0, -1), Eigen::Vector3d(0, 0, 1)).exists);
}

TEST_CASE("a finite plane reflects only where the specular point lies on it") {
  gpsatt::PlaneReflector wall;  // x = 7.5, facing −x, 2 m wide (y), 6 m high centred at z = 3
  wall.center = {7.5, 0.0, 3.0};
  wall.normal = {-1.0, 0.0, 0.0};
  wall.axis_u = {0.0, 1.0, 0.0};
  wall.half_u_m = 1.0;
  wall.half_v_m = 3.0;
  const Eigen::Vector3d antenna(0.0, 0.0, 1.3);
  // Satellite to the west, 30 deg up: specular point at y = 0, z = 1.3 + 7.5 tan 30°.
  const Eigen::Vector3d west(-std::cos(0.5236), 0.0, std::sin(0.5236));
  const auto ray = gpsatt::plane_reflection(wall, antenna, west);
  REQUIRE(ray.exists);
  CHECK_THAT(ray.extra_path_m, WithinAbs(2.0 * 7.5 * std::cos(0.5236), 1e-12));
  // Rotated 30 deg in azimuth, the specular point moves 7.5 tan 30° = 4.3 m sideways: off it.
  const Eigen::Vector3d skew(-std::cos(0.5236) * std::cos(0.5236),
                             std::cos(0.5236) * std::sin(0.5236), std::sin(0.5236));
  CHECK_FALSE(gpsatt::plane_reflection(wall, antenna, skew).exists);
}

TEST_CASE("a point scatterer: δ = |p − r| − (r − p)·s") {
  gpsatt::PointScatterer rod;
  rod.position = {-1.4, 0.3, 1.9};
  const Eigen::Vector3d p(0.5, 0.0, 1.3), s(0.0, 0.6, 0.8);
  const auto ray = gpsatt::point_scattering(rod, p, s);
  const Eigen::Vector3d d = rod.position - p;
  CHECK_THAT(ray.extra_path_m, WithinAbs(d.norm() - d.dot(s), 1e-12));
  CHECK_THAT(ray.arrival.norm(), WithinAbs(1.0, 1e-15));
}

TEST_CASE("the composite of direct and reflected signals is the two-ray phase and amplitude") {
  // Independently of phasors: the sum of the carriers cos(ωt) + α cos(ωt + β), sampled over
  // one period, projected on cos and sin (a discrete Fourier sum, exact for 64 samples).
  for (double alpha : {0.05, 0.3}) {
    for (double beta = -3.0; beta <= 3.0; beta += 0.5) {
      double in_phase = 0.0, quadrature = 0.0;
      for (int k = 0; k < 64; ++k) {
        const double wt = 2 * std::numbers::pi * k / 64.0;
        const double signal = std::cos(wt) + alpha * std::cos(wt + beta);
        in_phase += signal * std::cos(wt) * 2.0 / 64.0;
        quadrature -= signal * std::sin(wt) * 2.0 / 64.0;
      }
      // At antenna 1; antenna 2 sees no reflection, so the differential error is antenna 1's.
      const auto c = gpsatt::differential_composite(std::polar(alpha, beta), 0.0);
      CHECK_THAT(c.phase_error_rad, WithinAbs(std::atan2(quadrature, in_phase), 1e-12));
      CHECK_THAT(std::sqrt(c.power_factor[0]), WithinAbs(std::hypot(in_phase, quadrature), 1e-12));
      CHECK(c.power_factor[1] == 1.0);
      // Both antennas reflected: the difference of the two one-antenna errors.
      const auto d =
          gpsatt::differential_composite(std::polar(alpha, beta), std::polar(alpha, beta + 0.7));
      CHECK_THAT(d.phase_error_rad, WithinAbs(std::arg(1.0 + std::polar(alpha, beta)) -
                                                  std::arg(1.0 + std::polar(alpha, beta + 0.7)),
                                              1e-12));
    }
  }
}

TEST_CASE("the first-order generator has its design σ and lag-one autocorrelation") {
  // a = 0.98, b = 0.044 deg (the paper's fit): σ = b / √(1 − a²) = 0.2211 deg. For n samples of
  // an AR(1), the standard error of the sample σ is about σ √((1 + a²) / (2 n (1 − a²))) and
  // that of the lag-one autocorrelation √((1 − a²) / n); both at 4.5 standard errors.
  const gpsatt::Ar1Params p{0.98, 0.044};
  gpsatt::Ar1Process process(p);
  gpsatt::RandomStream stream({5, 0}, "test.ar1");
  constexpr int n = 400000;
  std::vector<double> x(n);
  x[0] = process.start(stream);
  for (int k = 1; k < n; ++k) x[static_cast<std::size_t>(k)] = process.step(stream);
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= n;
  double c0 = 0.0, c1 = 0.0;
  for (int k = 0; k < n; ++k) {
    c0 += (x[static_cast<std::size_t>(k)] - mean) * (x[static_cast<std::size_t>(k)] - mean);
    if (k > 0)
      c1 += (x[static_cast<std::size_t>(k)] - mean) * (x[static_cast<std::size_t>(k - 1)] - mean);
  }
  const double sigma = std::sqrt(c0 / (n - 1));
  const double design = 0.044 / std::sqrt(1 - 0.98 * 0.98);
  const double se_sigma = design * std::sqrt((1 + 0.98 * 0.98) / (2.0 * n * (1 - 0.98 * 0.98)));
  CHECK(std::abs(sigma - design) < 4.5 * se_sigma);
  CHECK(std::abs(c1 / c0 - 0.98) < 4.5 * std::sqrt((1 - 0.98 * 0.98) / n));
}

TEST_CASE("a recorded stream: interpolation, time scale, wrap, and bad files") {
  const auto r =
      gpsatt::parse_recorded_stream("t_s,error_deg\n0,0\n10,1\n20,-1\n", "r.csv", 2.0, true);
  const double deg = std::numbers::pi / 180;
  CHECK_THAT(r.at(2.5), WithinAbs(0.5 * deg, 1e-15));   // 2.5 s → 5 s of the record
  CHECK_THAT(r.at(7.5), WithinAbs(0.0, 1e-15));         // 15 s of the record
  CHECK_THAT(r.at(12.5), WithinAbs(0.5 * deg, 1e-15));  // 25 s wraps to 5 s
  const auto error = [](const std::string& text) {
    try {
      gpsatt::parse_recorded_stream(text, "r.csv", 1.0, true);
    } catch (const gpsatt::DataFileError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(error("t,e\n0,0\n1,1\n"), Catch::Matchers::Contains("r.csv:1:"));
  CHECK_THAT(error("t_s,error_deg\n0,0\n1,nan\n"), Catch::Matchers::Contains("r.csv:3:"));
  CHECK_THAT(error("t_s,error_deg\n0,0\n0,1\n"), Catch::Matchers::Contains("increase"));
  CHECK_THAT(error("t_s,error_deg\n0,0\n"), Catch::Matchers::Contains("two samples"));
}
