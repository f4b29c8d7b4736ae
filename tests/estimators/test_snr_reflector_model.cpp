// The reflector model's fit on a synthetic sky: satellites on great circles at the GPS
// satellites' angular rate, both antennas' C/N0 computed here from the image method (an
// infinite plane: δ_a = 2 h_a n·s, arriving from s − 2(n·s)n) and a point scatterer
// (δ_a = |p − r_a| − (p − r_a)·s), with the receiver's noise and 0.25 dB steps. The expected
// values are the truth the samples were made from.
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "estimators/snr_reflector_model.hpp"

using gpsatt::Reflector;
using gpsatt::ReflectorFitter;
using gpsatt::ReflectorModel;
using gpsatt::ReflectorModelConfig;

namespace {

constexpr double kLambda = 0.19029367279836488;
constexpr double kPi = std::numbers::pi;
constexpr double kDbToLn = 0.11512925464970229;

struct Truth {
  // A plane: unit normal n, antenna heights h_a over it; a point: p.
  bool plane = true;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  std::array<double, 2> height{};
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  std::complex<double> coefficient;
};

// w_a from the truth, written out independently of the code under test.
std::array<std::complex<double>, 2> truth_reflections(const std::vector<Truth>& truths,
                                                      const std::array<Eigen::Vector3d, 2>& r,
                                                      const Eigen::Vector3d& s,
                                                      double roll_off_db) {
  const double gamma = roll_off_db * kDbToLn;
  std::array<std::complex<double>, 2> w{};
  for (const Truth& t : truths) {
    for (std::size_t a = 0; a < 2; ++a) {
      double delta = 0.0, arrival_up = 0.0;
      if (t.plane) {
        const double ns = t.normal.dot(s);
        if (ns <= 0.0) continue;
        delta = 2.0 * t.height[a] * ns;
        arrival_up = (s - 2.0 * ns * t.normal).z();
      } else {
        const Eigen::Vector3d to = t.point - r[a];
        delta = to.norm() - to.dot(s);
        arrival_up = to.z() / to.norm();
      }
      const double g = std::exp(gamma * (arrival_up - s.z()));
      w[a] += t.coefficient * g * std::polar(1.0, -2.0 * kPi * delta / kLambda);
    }
  }
  return w;
}

struct Sky {
  struct Track {
    Eigen::Vector3d start, axis;
    int prn;
  };
  std::vector<Track> tracks;
  explicit Sky(unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> n;
    for (int k = 0; k < 10; ++k) {
      // The draws sequenced (a constructor's arguments are evaluated in an unspecified order:
      // g++ and clang++ made different skies), z first, as g++ does.
      const auto draw = [&]() {
        const double z = n(rng), y = n(rng), x = n(rng);
        return Eigen::Vector3d(x, y, z);
      };
      const Eigen::Vector3d a = draw().normalized();
      Eigen::Vector3d p = draw();
      p = (p - p.dot(a) * a).normalized();
      tracks.push_back({p, a, k + 1});
    }
  }
  // Each track's direction at t (GPS: about 2π per 12 h seen from the ground).
  Eigen::Vector3d at(const Track& k, double t) const {
    return Eigen::AngleAxisd(2.0 * kPi / 43082.0 * t, k.axis) * k.start;
  }
};

constexpr double kMaskSine = 0.17364817766693033;  // sin 10 deg

// The synthetic receiver: the body frame's baseline along x (1 m), C/N0 in dB at both antennas.
struct Receiver {
  Eigen::Vector3d baseline = Eigen::Vector3d::UnitX();
  std::array<Eigen::Vector3d, 2> r = {0.5 * Eigen::Vector3d::UnitX(),
                                      -0.5 * Eigen::Vector3d::UnitX()};
  double noise_db = 0.3, step_db = 0.25, roll_off_db = 10.0;
  std::mt19937 rng;
  std::normal_distribution<double> noise{0.0, 1.0};
  explicit Receiver(unsigned seed) : rng(seed + 100) {}
  std::array<double, 2> cn0_db(const std::vector<Truth>& truths, const Eigen::Vector3d& s) {
    const auto w = truth_reflections(truths, r, s, roll_off_db);
    std::array<double, 2> y{};
    for (std::size_t a = 0; a < 2; ++a) {
      const double db = 45.0 - roll_off_db * (1.0 - s.z()) +
                        20.0 * std::log10(std::abs(1.0 + w[a])) + noise_db * noise(rng);
      y[a] = step_db > 0.0 ? std::nearbyint(db / step_db) * step_db : db;
    }
    return y;
  }
};

double truth_phase(const std::vector<Truth>& truths, const Receiver& rx, const Eigen::Vector3d& s) {
  const auto w = truth_reflections(truths, rx.r, s, rx.roll_off_db);
  return std::arg((1.0 + w[0]) * std::conj(1.0 + w[1]));
}

// One epoch of the synthetic sky for the compensator: every satellite above the mask, its C/N0
// from the truths `truths_of(prn)` gives, its direction (the body frame is the sky's), used.
template <typename TruthsOf>
void synthetic_epoch(const Sky& sky, Receiver& rx, double t, const TruthsOf& truths_of,
                     gpsatt::GpsMeasurements& gps,
                     std::array<Eigen::Vector3d, gpsatt::kMaxTrackedSatellites>& s_body,
                     std::array<bool, gpsatt::kMaxTrackedSatellites>& used) {
  gps = gpsatt::GpsMeasurements{};
  for (const auto& k : sky.tracks) {
    const Eigen::Vector3d s = sky.at(k, t);
    if (s.z() < kMaskSine) continue;
    const auto j = static_cast<std::size_t>(gps.count);
    gps.observations[j].prn = k.prn;
    gps.observations[j].pass = 1;
    gps.observations[j].cn0_dbhz = rx.cn0_db(truths_of(k.prn), s);
    s_body[j] = s;
    used[j] = true;
    ++gps.count;
  }
}

struct Fitted {
  ReflectorModel model;
  gpsatt::ReflectorFitReport report;
  double phase_before_rms = 0.0, phase_after_rms = 0.0;
};

// `duration_s` of 1 Hz samples into the fitter, one fit, and the model's differential phase
// against the truth's over the hour after it.
Fitted fit_synthetic(const std::vector<Truth>& truths, double duration_s, unsigned seed,
                     double step_db = 0.25, int fit_samples = ReflectorModelConfig{}.fit_samples) {
  Receiver rx(seed);
  rx.step_db = step_db;
  ReflectorModelConfig config;
  config.fit_samples = fit_samples;
  Fitted out;
  out.model = ReflectorModel(rx.baseline, config.gain_roll_off_db);
  ReflectorFitter fitter(config, out.model);
  Sky sky(seed);
  for (double t = 0.0; t < duration_s; t += 1.0) {
    for (const auto& k : sky.tracks) {
      const Eigen::Vector3d s = sky.at(k, t);
      if (s.z() < kMaskSine) continue;
      const auto db = rx.cn0_db(truths, s);
      fitter.add(t, k.prn, 1, s, {db[0] * kDbToLn, db[1] * kDbToLn});
    }
  }
  out.report = fitter.fit(duration_s, out.model);
  double before = 0.0, after = 0.0;
  int n = 0;
  for (double t = duration_s; t < duration_s + 3600.0; t += 10.0) {
    for (const auto& k : sky.tracks) {
      const Eigen::Vector3d s = sky.at(k, t);
      if (s.z() < kMaskSine) continue;
      const double truth = truth_phase(truths, rx, s);
      const auto m = out.model.reflections(s);
      const double model = std::arg((1.0 + m[0]) * std::conj(1.0 + m[1]));
      before += truth * truth;
      after += (truth - model) * (truth - model);
      ++n;
    }
  }
  out.phase_before_rms = std::sqrt(before / n);
  out.phase_after_rms = std::sqrt(after / n);
  return out;
}

Truth tilted_ground() {
  // The single-reflector scenario's geometry: ground 1.3 m below the table's axis, the table
  // turned 20 deg, so that in the body frame the plane's normal is tilted and the antennas'
  // heights differ by sin 20 deg.
  Truth ground;
  ground.plane = true;
  ground.normal = Eigen::Vector3d(std::sin(0.35), 0.0, std::cos(0.35));
  ground.height = {1.3 + ground.normal.x() * 0.5, 1.3 - ground.normal.x() * 0.5};
  ground.coefficient = std::polar(0.4, kPi);
  return ground;
}

// The facility's two scatterers (the parapet's edge, the lightning rod) and a weak plane below.
std::vector<Truth> facility_like() {
  Truth parapet, rod, casing;
  parapet.plane = false;
  parapet.point = {0.0, -2.2, -0.35};
  parapet.coefficient = std::polar(0.12, 0.0);
  rod.plane = false;
  rod.point = {-1.4, 0.3, 0.6};
  rod.coefficient = std::polar(0.17, 0.0);
  casing.plane = true;
  casing.normal = Eigen::Vector3d::UnitZ();
  casing.height = {0.35, 0.45};  // tilted a little against the baseline
  casing.coefficient = std::polar(0.1, 2.0);
  return {parapet, rod, casing};
}

// The tilted ground's fit: published, a plane, its image of antenna 1, −2 h_1 n, to a
// centimetre, its coefficient, and at least 80 % of the differential phase's RMS removed over the
// next hour.
void check_ground_plane(const Fitted& f, const Truth& ground) {
  CHECK(f.report.published);
  REQUIRE(f.model.reflectors().size() >= 1);
  const Reflector& r = f.model.reflectors()[0];
  INFO("image error " << (r.vector + 2.0 * ground.height[0] * ground.normal).norm() << " m");
  CHECK(r.kind == Reflector::Kind::plane);
  CHECK((r.vector + 2.0 * ground.height[0] * ground.normal).norm() < 0.01);
  CHECK(std::abs(std::abs(r.coefficient) - 0.4) < 0.02);
  CHECK(f.phase_after_rms < 0.2 * f.phase_before_rms);
}

}  // namespace

TEST_CASE(
    "reflector model: one tilted ground plane is found and its phase predicted, on its "
    "window and on a quarter of it (fit_samples)",
    "[snr][reflector]") {
  const Truth ground = tilted_ground();
  const Fitted whole = fit_synthetic({ground}, 3.0 * 3600.0, 1);
  INFO("explained " << whole.report.validation_explained << ", phase RMS " << whole.phase_before_rms
                    << " -> " << whole.phase_after_rms << " rad");
  // Measured: 0.994 explained with one reflector (noise 0.3 dB in 0.25 dB steps, 30 s samples),
  // the image 2.2 mm off, 96 % of the phase RMS removed.
  CHECK(whole.report.validation_explained > 0.9);
  check_ground_plane(whole, ground);
  // The window's samples (3 h at 30 s, 1,359) thinned to every fourth by fit_samples = 400:
  // the same checks (measured: the image 3.3 mm off, |c| 0.001 off, 95 % removed), the report
  // counting the window's samples, and not the whole window's fit (which would give its bits).
  const Fitted thinned = fit_synthetic({ground}, 3.0 * 3600.0, 1, 0.25, 400);
  INFO("thinned: phase RMS " << thinned.phase_before_rms << " -> " << thinned.phase_after_rms
                             << " rad");
  REQUIRE(whole.report.samples > 1200);  // thinned: every ⌈N / 400⌉-th, 300 … 400 of them
  CHECK(thinned.report.samples == whole.report.samples);
  check_ground_plane(thinned, ground);
  CHECK(thinned.phase_after_rms != whole.phase_after_rms);
}

TEST_CASE("reflector compensator: fit_samples below a fit's least samples is refused",
          "[snr][reflector]") {
  const Eigen::Vector3d baseline(1.0, 0.0, 0.0);
  ReflectorModelConfig config;
  config.fit_samples = 99;
  CHECK_THROWS_AS(gpsatt::ReflectorCompensator(config, baseline), std::invalid_argument);
  config.fit_samples = 100;
  CHECK_NOTHROW(gpsatt::ReflectorCompensator(config, baseline));
}

TEST_CASE("reflector model: two scatterers and a plane, in 1 dB steps too", "[snr][reflector]") {
  const auto truths = facility_like();
  for (const double step : {0.25, 1.0}) {
    INFO("C/N0 step " << step << " dB");
    const Fitted f = fit_synthetic(truths, 4.0 * 3600.0, 2, step);
    INFO("explained " << f.report.validation_explained << " with " << f.report.reflectors
                      << ", phase RMS " << f.phase_before_rms << " -> " << f.phase_after_rms);
    CHECK(f.report.published);
    CHECK(f.report.reflectors >= 2);
    // The scatterers are found where they are (a centimetre), in the order of their power.
    int found = 0;
    for (const Reflector& r : f.model.reflectors()) {
      for (const Truth& t : truths)
        found += !t.plane && r.kind == Reflector::Kind::point && (r.vector - t.point).norm() < 0.01;
    }
    CHECK(found == 2);
    // Measured: 0.25 dB steps 72 % of the phase RMS removed, 1 dB steps 72 % (the two points
    // kept; the weak plane explains less than `min_gain` after them).
    CHECK(f.phase_after_rms < 0.3 * f.phase_before_rms);
  }
}

TEST_CASE("reflector model: C/N0 with no reflection in it is not modelled", "[snr][reflector]") {
  // No reflector: what the fit finds in the noise must fail the held-out gate.
  const Fitted f = fit_synthetic({}, 3.0 * 3600.0, 3);
  CHECK_FALSE(f.report.published);
  CHECK(f.model.empty());
  CHECK(f.report.validation_explained < ReflectorModelConfig{}.min_validation);
}

TEST_CASE("reflector compensator: causal, corrects where the model holds, abstains elsewhere",
          "[snr][reflector]") {
  // The ground plane for every satellite but one, whose C/N0 carries no fringe (as behind an
  // absorber; the first satellite high at 5.5 h): its gate must close, the others' stay open and
  // their corrections remove most of the truth's differential phase.
  const Truth ground = tilted_ground();
  Receiver rx(4);
  ReflectorModelConfig config;
  gpsatt::ReflectorCompensator compensator(config, rx.baseline);
  Sky sky(4);
  // Judged from 5 h to 6 h (fits at 0.25, 0.5, 1, 2, 4 h, the interval doubling, then every
  // 2 h; on this sparse sky, 4 satellites up at a time, the first to pass the publish gate is
  // the one at 4 h, and the passes' gates open as their C/N0 bears it out).
  constexpr double kJudged = 18000.0;
  int dark = 0;
  for (const auto& k : sky.tracks) {
    if (dark == 0 && sky.at(k, 5.5 * 3600.0).z() > 0.5) dark = k.prn;
  }
  REQUIRE(dark != 0);
  std::array<gpsatt::ReflectorPrediction, gpsatt::kMaxTrackedSatellites> out{};
  std::array<Eigen::Vector3d, gpsatt::kMaxTrackedSatellites> s_body{};
  std::array<bool, gpsatt::kMaxTrackedSatellites> used{};
  double before = 0.0, after = 0.0;
  int corrected_dark = 0, seen_dark = 0, corrections_before_first_fit = 0, n = 0;
  gpsatt::GpsMeasurements gps;
  const auto truths_of = [&](int prn) {
    return prn == dark ? std::vector<Truth>{} : std::vector<Truth>{ground};
  };
  for (double t = 0.0; t < 6.0 * 3600.0; t += 1.0) {
    synthetic_epoch(sky, rx, t, truths_of, gps, s_body, used);
    compensator.update(t, gps, s_body, used, out);
    for (int j = 0; j < gps.count; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      const auto& o = gps.observations[jj];
      if (t < config.first_fit_s) corrections_before_first_fit += out[jj].correction_cycles != 0.0;
      if (o.prn == dark) {
        if (t > kJudged) {
          ++seen_dark;
          corrected_dark += out[jj].abstained ? 0 : 1;
        }
        continue;
      }
      if (t <= kJudged) continue;
      const double truth = truth_phase({ground}, rx, s_body[jj]);
      const double residual = truth - 2.0 * kPi * out[jj].correction_cycles;
      before += truth * truth;
      after += residual * residual;
      ++n;
    }
  }
  CHECK(corrections_before_first_fit == 0);
  REQUIRE_FALSE(compensator.fits().empty());
  CHECK(compensator.fits().back().published);
  // Measured 76 % of the RMS removed on the satellites with the reflection (less than the fit
  // alone above: the dark satellite's flat C/N0 is in the window it is fitted to, and each
  // pass's gate opens only as its C/N0 bears the prediction out).
  INFO("RMS " << std::sqrt(before / n) << " -> " << std::sqrt(after / n) << " rad; dark PRN "
              << corrected_dark << " of " << seen_dark << " corrected");
  CHECK(std::sqrt(after) < 0.3 * std::sqrt(before));
  // The dark satellite's gate: its C/N0 bears out none of the predicted fringe (measured: closed
  // for every epoch judged).
  REQUIRE(seen_dark > 0);
  CHECK(corrected_dark < seen_dark / 20);
}

TEST_CASE("reflector compensator: max_reflectors outside what its batches hold is refused",
          "[snr][reflector]") {
  // The scenario keys bound it to 1 … 8 (BasisBatch::kReflectors); the class refuses it too.
  const Eigen::Vector3d baseline(1.0, 0.0, 0.0);
  for (const int bad : {0, 9}) {
    ReflectorModelConfig config;
    config.max_reflectors = bad;
    CHECK_THROWS_AS(gpsatt::ReflectorCompensator(config, baseline), std::invalid_argument);
  }
  ReflectorModelConfig eight;
  eight.max_reflectors = 8;
  CHECK_NOTHROW(gpsatt::ReflectorCompensator(eight, baseline));
}

TEST_CASE("attitude tracker: no lag on a ramp, noise cut by the fading memory's ratio",
          "[snr][reflector]") {
  // A fading-memory α-β filter (ζ = e^{−Δt/T}) passes a ramp without a bias; on white noise
  // its position's variance ratio is (1 − ζ)(1 + 4ζ + 5ζ²)/(1 + ζ)³ (Brookner, Tracking and
  // Kalman Filtering Made Easy, 1998, ch. 1), 0.0207 at T = 60 Δt: σ × 0.144.
  gpsatt::AngleTracker tracker(60.0);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1e-3);
  double sum = 0.0, sum2 = 0.0, predicted2 = 0.0;
  int n = 0;
  for (int k = 0; k < 20000; ++k) {
    const double t = k;
    // A ramp through ±π, to check the wrap.
    const double truth = std::remainder(3.0 + 2e-4 * t, 2.0 * kPi);
    const double ahead = tracker.predict(t, 0.0);
    const double e = std::remainder(tracker.update(t, truth + noise(rng)) - truth, 2.0 * kPi);
    if (k < 1000) continue;
    sum += e;
    sum2 += e * e;
    predicted2 += std::pow(std::remainder(ahead - truth, 2.0 * kPi), 2);
    ++n;
  }
  const double zeta = std::exp(-1.0 / 60.0);
  const double ratio =
      std::sqrt((1.0 - zeta) * (1.0 + 4.0 * zeta + 5.0 * zeta * zeta) / std::pow(1.0 + zeta, 3));
  const double rms = std::sqrt(sum2 / n);
  INFO("rms " << rms << " against " << ratio * 1e-3 << ", mean " << sum / n);
  // 19000 epochs with a memory of 60: about 160 independent stretches, the rms to ±6 % (1σ);
  // ±20 % here. The mean: σ_rms / √160 ≈ 1.2e-5; a lag of one epoch on the ramp would be 2e-4.
  CHECK(std::abs(rms / (ratio * 1e-3) - 1.0) < 0.2);
  CHECK(std::abs(sum / n) < 5e-5);
  // One epoch ahead, the prediction is about as good (its error adds the rate's noise).
  CHECK(std::sqrt(predicted2 / n) < 1.5 * rms);
  // A gap of more than 10 memories restarts it at the new angle.
  CHECK(tracker.update(20000.0 + 700.0, 1.0) == 1.0);
}

namespace {

// The compensator on the synthetic sky, 0.5 Hz, the ground plane `before` until `change_s` and
// `after` from then on; its fits' list at the end. The search at its default 400 samples, the
// simplex on fewer than by default (600: the test is of the schedule, and its fits are the cost
// of a sanitizer build).
std::vector<gpsatt::ReflectorFitReport> run_compensator(ReflectorModelConfig config,
                                                        const Truth& before, const Truth& after,
                                                        double change_s, double duration_s) {
  config.discovery_samples = 400;
  config.refine_samples = 600;
  Receiver rx(5);
  gpsatt::ReflectorCompensator compensator(config, rx.baseline);
  Sky sky(5);
  std::array<gpsatt::ReflectorPrediction, gpsatt::kMaxTrackedSatellites> out{};
  std::array<Eigen::Vector3d, gpsatt::kMaxTrackedSatellites> s_body{};
  std::array<bool, gpsatt::kMaxTrackedSatellites> used{};
  gpsatt::GpsMeasurements gps;
  for (double t = 0.0; t <= duration_s; t += 2.0) {
    const std::vector<Truth> truths = {t < change_s ? before : after};
    synthetic_epoch(
        sky, rx, t, [&](int) { return truths; }, gps, s_body, used);
    compensator.update(t, gps, s_body, used, out);
  }
  for (const auto& f : compensator.fits()) {
    UNSCOPED_INFO("t " << f.t_s << " samples " << f.samples << " reflectors " << f.reflectors
                       << " explained " << f.validation_explained << " published " << f.published
                       << " confirmed " << f.confirmed << " searched " << f.searched);
  }
  return compensator.fits();
}

}  // namespace

TEST_CASE("reflector compensator: a check replaces the refit while the model holds, not after",
          "[snr][reflector]") {
  // The tilted ground plane, then from 24000 s the same plane 0.3 m lower (the fringes of every
  // satellite change). Default schedule: fits at 0.25, 0.5, 1, 2 h and at 4 h on the first full
  // window, then every 2 h a check of the model on the samples since the last fit or check.
  // The check at 6 h holds it (the plane unchanged; measured 0.994 of the new samples' C/N0
  // explained); the one at 8 h, on samples two-thirds of which are from the lower plane, fails
  // and the refit is done: on a window two-thirds the plane as it was, it does not pass the
  // held-out gate (the held-out quarter is the lower plane) and the model in use, explaining
  // less of it than `min_validation`, is retracted; the fit at 10 h, on a window mostly the
  // lower plane, publishes it (its image of antenna 1 measured 12 mm off, the old plane's 0.6 m:
  // a sixth of the window is still the plane as it was, and the search has few samples).
  const Truth ground = tilted_ground();
  Truth lower = ground;
  lower.height = {ground.height[0] + 0.3, ground.height[1] + 0.3};
  const auto fits = run_compensator(ReflectorModelConfig{}, ground, lower, 24000.0, 36000.0);
  REQUIRE(fits.size() == 8);
  CHECK(fits[2].published);  // fits on a growing window: never replaced
  CHECK(fits[3].published);
  for (std::size_t k = 0; k < 5; ++k) CHECK_FALSE(fits[k].confirmed);
  CHECK(fits[4].t_s == 14400.0);
  CHECK(fits[4].published);
  // 6 h: confirmed, the model in use as it was.
  CHECK(fits[5].t_s == 21600.0);
  CHECK(fits[5].confirmed);
  CHECK_FALSE(fits[5].published);
  CHECK(fits[5].validation_explained > 0.9);
  REQUIRE(fits[5].model_reflectors == fits[4].model_reflectors);
  CHECK(fits[5].model[0].vector == fits[4].model[0].vector);
  CHECK(fits[5].model[0].coefficient == fits[4].model[0].coefficient);
  // 8 h: the check fails, the refit is done, the model retracted.
  CHECK(fits[6].t_s == 28800.0);
  CHECK_FALSE(fits[6].confirmed);
  CHECK_FALSE(fits[6].published);
  CHECK(fits[6].model_reflectors == 0);
  // The searches: at the first fit, then not while the plane holds (the one at 0.5 h found no
  // second reflector), again at 8 h, where the model explains less of the window.
  CHECK(fits[1].searched);
  CHECK_FALSE(fits[4].searched);
  CHECK(fits[6].searched);
  // 10 h: the lower plane, its image −2 h_1 n to 5 cm.
  CHECK(fits[7].t_s == 36000.0);
  CHECK(fits[7].published);
  REQUIRE(fits[7].model_reflectors >= 1);
  const Reflector& r = fits[7].model[0];
  CHECK(r.kind == Reflector::Kind::plane);
  INFO("image error " << (r.vector + 2.0 * lower.height[0] * lower.normal).norm() << " m");
  CHECK((r.vector + 2.0 * lower.height[0] * lower.normal).norm() < 0.05);
}

TEST_CASE("reflector compensator: checks in a row at most max_confirmations", "[snr][reflector]") {
  // The plane unchanged, 8 h: with at most one check in a row the one at 6 h keeps the model and
  // the refit at 8 h is done (and publishes); with none, 6 h is a refit, the old schedule.
  const Truth ground = tilted_ground();
  ReflectorModelConfig one;
  one.max_confirmations = 1;
  const auto a = run_compensator(one, ground, ground, 1e9, 28800.0);
  REQUIRE(a.size() == 7);
  CHECK(a[5].confirmed);
  CHECK_FALSE(a[6].confirmed);
  CHECK(a[6].published);
  ReflectorModelConfig none;
  none.max_confirmations = 0;
  const auto b = run_compensator(none, ground, ground, 1e9, 21600.0);
  REQUIRE(b.size() == 6);
  for (const auto& f : b) CHECK_FALSE(f.confirmed);
  CHECK(b[5].published);
}

TEST_CASE(
    "reflector compensator: a search that found nothing is not repeated while the model holds",
    "[snr][reflector]") {
  // The plane unchanged, 8 h, every refit done: the fit at 0.5 h (the first with enough
  // samples) finds it and searches once more in vain; the five fits after it refine the plane
  // without a search (its share of the training C/N0 within search_margin of that fit's), also
  // those at 6 and 8 h, whose window (4 h) no longer holds the samples of that search, and
  // publish what they publish with every search done, to the bit (the searches they skip would
  // find nothing either).
  const Truth ground = tilted_ground();
  ReflectorModelConfig config;
  config.max_confirmations = 0;
  const auto skipped = run_compensator(config, ground, ground, 1e9, 28800.0);
  config.search_margin = -1.0;
  const auto every = run_compensator(config, ground, ground, 1e9, 28800.0);
  REQUIRE(skipped.size() == 7);
  REQUIRE(every.size() == 7);
  CHECK(skipped[1].searched);
  CHECK(skipped[6].t_s == 28800.0);
  for (std::size_t k = 1; k < 7; ++k) {
    CHECK(every[k].searched);
    if (k > 1) CHECK_FALSE(skipped[k].searched);
    CHECK(skipped[k].published == every[k].published);
    REQUIRE(skipped[k].model_reflectors == every[k].model_reflectors);
    for (int i = 0; i < skipped[k].model_reflectors; ++i) {
      const auto ii = static_cast<std::size_t>(i);
      CHECK(skipped[k].model[ii].vector == every[k].model[ii].vector);
      CHECK(skipped[k].model[ii].coefficient == every[k].model[ii].coefficient);
    }
  }
  CHECK(skipped[6].published);
  CHECK(skipped[6].model_reflectors == 1);
}

TEST_CASE("reflector compensator: a search that found nothing on an empty model is repeated",
          "[snr][reflector]") {
  // No reflection for 4 h, then the plane: the searches on the C/N0 noise find nothing worth
  // publishing (the one at 4 h not even a first reflector); with no reflector in the model its
  // share of the C/N0 is 0 whatever appears, so every fit searches again and the first after
  // the plane appears, on a window more than half of it without, publishes a model (the plane
  // and two weak reflectors, measured).
  Truth none = tilted_ground();
  none.coefficient = 0.0;
  ReflectorModelConfig config;
  config.max_confirmations = 0;
  const auto fits = run_compensator(config, none, tilted_ground(), 15000.0, 21600.0);
  REQUIRE(fits.size() == 6);
  for (std::size_t k = 1; k < 6; ++k) CHECK(fits[k].searched);
  for (std::size_t k = 0; k < 5; ++k) CHECK(fits[k].model_reflectors == 0);
  CHECK(fits[4].reflectors == 0);
  CHECK(fits[5].published);
  CHECK(fits[5].model_reflectors >= 1);
}
