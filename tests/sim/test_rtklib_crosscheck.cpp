// RTKLIB as the outside reference: the synthetic chain's RINEX files processed by rnx2rtkp
// (Debian's rtklib, installed by scripts/setup: this test fails, not skips, without it) in
// moving-base mode, L1, GPS only; its baseline against the truth and against gpsatt's own LS
// attitude on the same epochs.
//
// The geometry of the facility: the table's axis is horizontal (body = R_y(θ) R_z(heading)
// · ENU), the baseline antenna 1 → antenna 2 is body (−1, 0, 0), so in ENU it is
// R_z(h)ᵀ (−cos θ, 0, sin θ): its heading atan2(E, N) is the table's heading, its tilt
// θ = atan2(v_z, −v_x) with v = R_z(h) b the table angle that gpsatt estimates.
#include <sys/wait.h>

#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "../temp_dir.hpp"
#include "models/frames.hpp"
#include "models/measurement_record.hpp"
#include "sim/engine/run.hpp"
#include "sim/io/csv_table.hpp"
#include "sim/io/statistics.hpp"
#include "sim/scenario/scenario_loader.hpp"

namespace fs = std::filesystem;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Where the antennas are: the facility (reference frame ENU, heading 30 deg, the table at 20
// deg) or a spacecraft in LEO (reference frame LVLH, no heading, θ the closed loop's).
struct Geometry {
  bool leo = false;
  double heading_deg = 0.0;
  bool epoch_bias = false;  // separate clocks: gpsatt's LS has a common offset unknown too
};

std::string leo_yaml() {
  return "name: rtklib_leo\nseed: 1\nduration_s: 600\n"
         "gps:\n  start: {date: \"2020-01-01T00:00:00\"}\n  constellation: {source: builtin}\n"
         "  platform: {type: leo, altitude_km: 800, inclination_deg: 98.6}\n"
         "multipath: []\noutput: {rinex: true}\n";
}

std::string facility_yaml(bool multipath, const std::string& receiver = "") {
  return std::string("name: rtklib_facility\nseed: 1\nduration_s: 600\n") +
         "controller: {reference: {type: constant, value_deg: 20}}\n"
         "gps:\n  start: {date: \"2020-01-01T00:00:00\"}\n  constellation: {source: builtin}\n"
         "  platform: {type: ground, attitude: reference, heading_deg: 30}\n"
         "  antennas: {line_bias_mm: 12}\n" +
         (multipath ? "multipath: [{type: preset, name: estec_facility}]\n" : "multipath: []\n") +
         "receiver: {" + receiver +
         "software: {line_bias: {mode: known, known_mm: 12}}}\n"
         "output: {rinex: true}\n";
}

// The baseline's heading (deg, atan2(E, N)) of an ENU baseline, and the angle θ (deg) about
// the single axis of a baseline in the reference frame.
double heading_deg(const Eigen::Vector3d& b) { return std::atan2(b.x(), b.y()) / kDeg; }
double tilt_deg(const Geometry& geometry, const Eigen::Vector3d& b) {
  const Eigen::Vector3d v = gpsatt::frame_rotation_z(geometry.heading_deg * kDeg) * b;
  return std::atan2(v.z(), -v.x()) / kDeg;
}
Eigen::Vector3d true_baseline(const Geometry& geometry, double theta_deg) {
  return gpsatt::body_from_reference(theta_deg * kDeg, {geometry.heading_deg * kDeg, 0.0})
             .transpose() *
         Eigen::Vector3d(-1.0, 0.0, 0.0);
}
// Geodetic latitude and longitude of an ECEF point (Bowring, WGS-84; to 1e-9 rad in LEO).
Eigen::Matrix3d enu_at(const Eigen::Vector3d& x) {
  const double a = 6378137.0, f = 1.0 / 298.257223563, e2 = f * (2.0 - f);
  const double p = std::hypot(x.x(), x.y());
  double lat = std::atan2(x.z(), p * (1.0 - e2));
  for (int i = 0; i < 5; ++i) {
    const double n = a / std::sqrt(1.0 - e2 * std::sin(lat) * std::sin(lat));
    const double h = p / std::cos(lat) - n;
    lat = std::atan2(x.z(), p * (1.0 - e2 * n / (n + h)));
  }
  return gpsatt::enu_from_ecef(lat, std::atan2(x.y(), x.x()));
}
// ∂f/∂b by central differences.
template <class F>
Eigen::Vector3d gradient(F f, const Eigen::Vector3d& b) {
  Eigen::Vector3d g;
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d[i] = 1e-6;
    g[i] = (f(b + d) - f(b - d)) / 2e-6;
  }
  return g;
}

struct Figures {
  int epochs = 0, fixed = 0;
  gpsatt::RunningStatistics rtk_heading, rtk_tilt, rtk_length, gpsatt_tilt, difference;
  gpsatt::RunningStatistics predicted_heading_var, predicted_tilt_var, predicted_length_var,
      predicted_gpsatt_var;
};

std::string shell(const std::string& command, int& status) {
  std::string out;
  FILE* p = popen(command.c_str(), "r");
  if (p == nullptr) {
    status = -1;
    return out;
  }
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, p) != nullptr) out += buffer;
  const int s = pclose(p);
  status = WIFEXITED(s) ? WEXITSTATUS(s) : -1;
  return out;
}

Figures crosscheck(const std::string& yaml, const Geometry& geometry, const fs::path& dir) {
  int status = 0;
  const std::string rnx2rtkp = shell("command -v rnx2rtkp", status);
  INFO("rnx2rtkp is not installed: scripts/setup installs Debian's rtklib");
  REQUIRE(status == 0);
  const auto loaded = gpsatt::load_scenario_text(yaml, "<test>");
  gpsatt::run_scenario(loaded, dir);
  const std::string conf =
      std::string(GPSATT_SOURCE_DIR) + "/tests/reference/rtklib_l1_movingbase.conf";
  const fs::path r = dir / "rinex";
  const std::string command = "rnx2rtkp -k " + conf + " -p 4 -f 1 -a -t " +
                              (r / "rover.obs").string() + " " + (r / "base.obs").string() + " " +
                              (r / "nav.rnx").string() + " -o " + (dir / "out.pos").string() +
                              " 2>/dev/null";
  shell(command, status);
  REQUIRE(status == 0);

  // The truth and gpsatt's solution by time; the satellites of each epoch (ENU lines of sight).
  const gpsatt::CsvTable ts = gpsatt::read_csv_table(dir / "timeseries.csv");
  const gpsatt::CsvTable obs = gpsatt::read_csv_table(dir / "observations.csv");
  const auto col = [](const gpsatt::CsvTable& t, const char* name) {
    const int c = t.column(name);
    REQUIRE(c >= 0);
    return static_cast<std::size_t>(c);
  };
  std::map<long, std::vector<std::string>> epoch;
  for (const auto& row : ts.rows) epoch[std::lround(std::stod(row[col(ts, "t_s")]))] = row;
  struct Line {
    Eigen::Vector3d s;
    bool fixed;
  };
  std::map<long, std::vector<Line>> lines;
  for (const auto& row : obs.rows) {
    const double az = std::stod(row[col(obs, "azimuth_deg")]) * kDeg;
    const double el = std::stod(row[col(obs, "elevation_deg")]) * kDeg;
    lines[std::lround(std::stod(row[col(obs, "t_s")]))].push_back(
        {Eigen::Vector3d(std::cos(el) * std::sin(az), std::cos(el) * std::cos(az), std::sin(el)),
         row[col(obs, "fixed")] == "1"});
  }

  // The record's differential-phase noise: 2.5 mm (receiver.phase_noise_std_mm), on the single
  // difference; the double difference is its LS with a common offset per epoch.
  const double sigma_m = 2.5e-3;
  Figures f;
  std::ifstream pos(dir / "out.pos");
  std::string text;
  while (std::getline(pos, text)) {
    if (text.empty() || text[0] == '%') continue;
    std::istringstream in(text);
    std::string date, time;
    double e, n, u;
    int q;
    in >> date >> time >> e >> n >> u >> q;
    const long t = std::stol(time.substr(0, 2)) * 3600 + std::stol(time.substr(3, 2)) * 60 +
                   std::lround(std::stod(time.substr(6))) - 18;  // the start: 00:00:18 GPST
    ++f.epochs;
    if (q != 1) continue;
    ++f.fixed;
    const auto& row = epoch.at(t);
    const double theta = std::stod(row[col(ts, "truth_antenna_theta_deg")]);
    // RTKLIB's ENU is that of its base position; the reference frame is ENU at the site (the
    // same to 1e-6 rad) or LVLH in orbit.
    Eigen::Matrix3d reference_from_enu = Eigen::Matrix3d::Identity();
    if (geometry.leo) {
      const auto state =
          gpsatt::circular_orbit_state(loaded.scenario.gps.platform.orbit, static_cast<double>(t));
      reference_from_enu = state.reference_from_ecef * enu_at(state.receiver_ecef).transpose();
    }
    const Eigen::Vector3d truth = true_baseline(geometry, theta);
    const Eigen::Vector3d b = reference_from_enu * Eigen::Vector3d(e, n, u);
    const Eigen::Matrix3d enu_from_reference = reference_from_enu.transpose();
    const auto heading = [&](const Eigen::Vector3d& x) {
      return heading_deg(enu_from_reference * x);
    };
    const auto tilt = [&](const Eigen::Vector3d& x) { return tilt_deg(geometry, x); };
    f.rtk_heading.add(std::remainder(heading(b) - heading(truth), 360.0));
    f.rtk_tilt.add(tilt(b) - theta);
    f.rtk_length.add(b.norm() - 1.0);
    // The noise alone would give RTKLIB the covariance σ² (GᵀG)⁻¹ of G = [s_jᵀ 1] over the
    // satellites above its 10 deg mask (equal weights; RTKLIB weights by elevation).
    Eigen::Matrix4d normal = Eigen::Matrix4d::Zero();
    double gpsatt_information = 0.0, gpsatt_sum = 0.0;
    int gpsatt_fixed = 0;
    const Eigen::Vector3d db_dtheta =
        (true_baseline(geometry, theta + 1e-4) - true_baseline(geometry, theta - 1e-4)) /
        (2e-4 * kDeg);
    for (const Line& l : lines.at(t)) {
      if ((enu_from_reference * l.s).z() >= std::sin(10.0 * kDeg)) {
        Eigen::Vector4d g;
        g << l.s, 1.0;
        normal += g * g.transpose();
      }
      if (l.fixed) {
        gpsatt_information += std::pow(db_dtheta.dot(l.s), 2);
        gpsatt_sum += db_dtheta.dot(l.s);
        ++gpsatt_fixed;
      }
    }
    // With a common offset unknown, θ's information is what the offset leaves: Σh² − (Σh)²/n.
    if (geometry.epoch_bias && gpsatt_fixed > 0)
      gpsatt_information -= gpsatt_sum * gpsatt_sum / gpsatt_fixed;
    const Eigen::Matrix3d cov = sigma_m * sigma_m * normal.inverse().topLeftCorner<3, 3>();
    const auto var = [&](const Eigen::Vector3d& g) { return g.dot(cov * g); };
    f.predicted_heading_var.add(var(gradient(heading, truth)));
    f.predicted_tilt_var.add(var(gradient(tilt, truth)));
    f.predicted_length_var.add(var(truth.normalized()));
    if (row[col(ts, "raw_valid")] == "1") {
      const double raw = std::stod(row[col(ts, "raw_theta_deg")]);
      f.gpsatt_tilt.add(raw - theta);
      f.difference.add(tilt(b) - raw);
      f.predicted_gpsatt_var.add(sigma_m * sigma_m / gpsatt_information / (kDeg * kDeg));
    }
  }
  return f;
}

void print(const char* what, const Figures& f) {
  std::printf(
      "RTKLIB cross-check, %s: %d of %d epochs fixed; RTKLIB heading error %.4f ± %.4f deg "
      "(predicted σ %.4f), tilt %.4f ± %.4f (%.4f), length %.2f ± %.2f mm (%.2f); gpsatt "
      "tilt %.4f ± %.4f deg (%.4f); RTKLIB − gpsatt %.4f ± %.4f deg\n",
      what, f.fixed, f.epochs, f.rtk_heading.mean(), f.rtk_heading.sigma(),
      std::sqrt(f.predicted_heading_var.mean()), f.rtk_tilt.mean(), f.rtk_tilt.sigma(),
      std::sqrt(f.predicted_tilt_var.mean()), f.rtk_length.mean() * 1e3, f.rtk_length.sigma() * 1e3,
      std::sqrt(f.predicted_length_var.mean()) * 1e3, f.gpsatt_tilt.mean(), f.gpsatt_tilt.sigma(),
      std::sqrt(f.predicted_gpsatt_var.mean()), f.difference.mean(), f.difference.sigma());
}

void check_noise_only(const Figures& f) {
  // RTKLIB fixes within seconds with 2.5 mm noise and 7–9 satellites: allow 5 % float.
  CHECK(f.epochs == 601);
  CHECK(f.fixed >= 0.95 * f.epochs);
  // White noise: independent epochs. Each mean within 4σ/√n of zero (σ the sample's); each σ
  // within 30 % of the equal-weight LS prediction from the noise and the geometry (RTKLIB's
  // elevation weighting is not optimal for equal noise, and its cross-epoch filter is not
  // zero: measured ratios 1.04 heading, 1.05 tilt, 1.18 length, seed 1).
  const double n = static_cast<double>(f.fixed);
  for (const auto* s : {&f.rtk_heading, &f.rtk_tilt, &f.rtk_length}) {
    CHECK(std::abs(s->mean()) < 4.0 * s->sigma() / std::sqrt(n));
  }
  CHECK(f.rtk_heading.sigma() == Approx(std::sqrt(f.predicted_heading_var.mean())).epsilon(0.3));
  CHECK(f.rtk_tilt.sigma() == Approx(std::sqrt(f.predicted_tilt_var.mean())).epsilon(0.3));
  CHECK(f.rtk_length.sigma() == Approx(std::sqrt(f.predicted_length_var.mean())).epsilon(0.3));
  // gpsatt's single-axis LS (θ only, the line bias known): its σ is the LS prediction within
  // 4/√(2n) (about 12 %), its mean within 4σ/√n; RTKLIB and gpsatt agree on θ within the
  // standard error of their difference.
  const double m = static_cast<double>(f.gpsatt_tilt.count());
  REQUIRE(m >= 0.95 * n);
  CHECK(std::abs(f.gpsatt_tilt.mean()) < 4.0 * f.gpsatt_tilt.sigma() / std::sqrt(m));
  CHECK(std::abs(f.gpsatt_tilt.sigma() / std::sqrt(f.predicted_gpsatt_var.mean()) - 1.0) <
        4.0 / std::sqrt(2.0 * m));
  CHECK(std::abs(f.difference.mean()) < 4.0 * f.difference.sigma() / std::sqrt(m));
}

}  // namespace

TEST_CASE("RTKLIB's moving-base baseline from the RINEX files: receiver noise only", "[rtklib]") {
  gpsatt::test::TempDir dir("gpsatt-rtklib");
  const Figures f = crosscheck(facility_yaml(false), {false, 30.0}, dir.path());
  print("noise only", f);
  check_noise_only(f);
}

TEST_CASE("RTKLIB's moving-base baseline from two receivers' files (separate clocks)", "[rtklib]") {
  // The antennas' clocks 0.2 ms apart and drifting: the files carry the clock difference and
  // the sampling offset it causes (up to 0.8 cycles per satellite), which RTKLIB resolves from
  // each receiver's own position solution and gpsatt's software from its epoch bias (the
  // record carries the common term only). RTKLIB must do as well as with one clock, and gpsatt
  // as its LS with the offset unknown predicts (a larger σ: on a tilted table the offset and θ
  // move the phases alike).
  gpsatt::test::TempDir dir("gpsatt-rtklib-clocks");
  const Figures f =
      crosscheck(facility_yaml(false, "clocks: separate, "), {false, 30.0, true}, dir.path());
  print("noise only, separate clocks", f);
  check_noise_only(f);
}

TEST_CASE("RTKLIB's moving-base baseline in LEO (both antennas at 7.5 km/s): noise only",
          "[rtklib]") {
  gpsatt::test::TempDir dir("gpsatt-rtklib-leo");
  const Figures f = crosscheck(leo_yaml(), {true, 0.0}, dir.path());
  print("LEO, noise only", f);
  check_noise_only(f);
}

TEST_CASE("RTKLIB's moving-base baseline at the facility, with its multipath", "[rtklib]") {
  gpsatt::test::TempDir dir("gpsatt-rtklib-facility");
  const Figures f = crosscheck(facility_yaml(true), {false, 30.0}, dir.path());
  print("ESTEC facility multipath", f);
  // Multipath of about 10 deg of phase (5 mm) at each antenna pair, slowly varying: the errors
  // are correlated over minutes, so no 1/√n. On a 1 m baseline 5 mm is 0.3 deg; bounds of
  // three times that for RTKLIB's heading and tilt, 1 cm for its length, and gpsatt's θ
  // (its own LS, no free heading) within 0.5 deg.
  CHECK(f.fixed >= 0.9 * f.epochs);
  CHECK(std::abs(f.rtk_heading.mean()) < 1.0);
  CHECK(f.rtk_heading.sigma() < 1.0);
  CHECK(std::abs(f.rtk_tilt.mean()) < 1.0);
  CHECK(f.rtk_tilt.sigma() < 1.0);
  CHECK(std::abs(f.rtk_length.mean()) < 0.01);
  CHECK(std::abs(f.gpsatt_tilt.mean()) < 0.5);
  CHECK(f.gpsatt_tilt.sigma() < 0.5);
}
