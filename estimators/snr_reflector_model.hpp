// The SNR technique among several reflectors: a sky-wide model of the reflectors around the
// antennas, fitted blind and causally to both antennas' C/N0, whose quadrature predicts the
// differential phase error (estimators/SNR.md, "The reflector model").
//
// For antenna a and a satellite in the body-frame direction s, the composite signal is
// z_a = 1 + w_a, w_a = Σ_i c_i g_ia e^{−j2π δ_ia / λ}, with c_i a complex coefficient per
// reflector, g_ia the antenna's gain towards the reflected ray over its gain towards the
// satellite, δ_ia the extra path. Then ln|z_a| ≈ Re w_a is what the C/N0 moves by (less the
// direct signal's trend with elevation), and arg z_a ≈ Im w_a is the phase error: the same
// fringes in quadrature. Each reflector is one of
//   point  a scatterer at p (body frame, from the baseline's midpoint), seen by both antennas:
//          δ_ia = |p − r_a| − (p − r_a)·s, arriving from (p − r_a) / |p − r_a|;
//   plane  an infinite plane with unit normal n and the antennas at heights h_a over it,
//          δ_ia = 2 h_a (n·s) where n·s > 0 (the satellite on the antennas' side), arriving
//          from s − 2 (n·s) n;
// c_i is shared by the two antennas, so that one antenna's sign ambiguity (a reflector at
// −v with c̄ gives the same C/N0 as one at v with c) is resolved by the other's.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include "estimators/enum_names.hpp"
#include "models/measurement_record.hpp"

namespace gpsatt {

enum class SnrMethod { regions, reflector_model };
inline constexpr std::array<EnumName<SnrMethod>, 2> kSnrMethodNames = {
    {{SnrMethod::regions, "regions"}, {SnrMethod::reflector_model, "reflector_model"}}};

struct ReflectorModelConfig {
  // The antenna's gain roll-off the software assumes (dB at the horizon; the data sheet).
  double gain_roll_off_db = 10.0;
  // The fit's samples: each satellite's C/N0 and direction averaged over this interval, kept
  // over the last `window_s`.
  double decimation_s = 30.0;
  double window_s = 14400.0;
  // The first fit, from the start of the run, and the refits after it; each is applied from
  // the epoch after it only (causal).
  // Fits at first_fit_s × 1, 2, 4, … after the first epoch (the interval doubling), then every
  // refit_interval_s once the interval reaches it.
  double first_fit_s = 900.0;
  double refit_interval_s = 7200.0;
  // The search for a new reflector: a grid of its position (or image) relative to each
  // antenna, ±extent_m in steps, on at most discovery_samples of the window. A segment's power
  // (below) has lobes about λ over its line of sight's turn wide, half a metre for 0.35 rad:
  // steps of 0.15, 0.2, 0.25 and 0.3 m remove 89.7, 90.5, 90.1, 90.5 % of the multipath with
  // one reflector, 59.8, 60.2, 61.0, 59.7 % at the facility and 78.9, 79.0, 78.9, 78.9 % at LEO
  // (20 seeds × 24 h each), the fine stage resolving the peak; 0.25 has 4.4 times fewer cells
  // than 0.15 (these with refine_samples and fit_samples as below). The search costs a complex
  // product per cell and sample: at 400 samples (LEO's first fit uses 350, every third of its
  // 1,050) the facility's figures at each step are within 0.4 points of those at 1000 with the
  // other two counts doubled (60.2, 60.6, 61.2, 59.7 %); at 300, 61.0 % at 0.25 m but 56.1 and
  // 57.2 % at 0.15 and 0.2 m; at 200, 60.0 % at 0.25 m (sd 0.9). 400 alone, the other two
  // doubled: 89.2, 61.1, 78.9 % over 20 seeds against 1000's 89.2, 61.2, 78.9.
  double extent_m = 3.0;
  double grid_step_m = 0.25;
  int discovery_samples = 400;
  // A reflector's position is refined (the simplex, each evaluation a least squares over the
  // training window) on at most this many of the fit's training samples, spread; the
  // coefficients are then fitted on all the fit's samples (fit_samples). (Halved from 2000,
  // alone: 89.1, 60.9, 78.9 % over 20 seeds against 89.2, 61.2, 78.9; at 600, 60.4 % at the
  // facility.)
  int refine_samples = 1000;
  // A fit's window, and a check's new samples, are used at most so many, spread: every
  // ⌈N / fit_samples⌉-th of N (between half of fit_samples and all of it; LEO's 9,900 at 5 s
  // → 1,980, the facility's 3,400 at 30 s → 1,700). A fit's least squares, Gauss–Newton passes
  // and shares are each a pass over them: its cost bounded whatever the window and the
  // decimation. (Halved from 4000, alone: 89.2, 61.1, 79.1 % over 20 seeds; at 1200, 60.7 % at
  // the facility.)
  int fit_samples = 2000;
  // The coarse stage's coherent segments: a satellite pass's consecutive samples, at most this
  // many (80 at 30 s: 40 min, over which the line of sight turns about 0.35 rad).
  int segment_samples = 80;
  // The coarse stage's best peaks of each kind (points, planes) that the fine stage searches
  // around; the fine stage's best is the candidate.
  int candidates = 3;
  int max_reflectors = 4;  // 1 … 8 (BasisBatch::kReflectors)
  // A new reflector is kept when it explains this share of the de-trended C/N0 variance.
  double min_gain = 0.01;
  // The publish gate: the last share of the window is held out, and the model published only
  // when it explains at least `min_validation` of the held-out de-trended C/N0 variance; the
  // model in use is retracted when a refit finds it explaining less.
  double holdout_share = 0.25;
  double min_validation = 0.5;
  double max_coefficient = 0.5;
  // The per-satellite gate: over this time constant, the share of its own predicted C/N0
  // deviation that the model's prediction accounts for, (raw − residual) / (predicted + floor)
  // powers, both antennas' together;
  // below `gate_min_explained`, or before `gate_min_samples` epochs of the pass, it abstains.
  double gate_time_constant_s = 600.0;
  // The attitude the lines of sight are turned into the body frame with: the compensated LS
  // attitudes of the epochs before, through a fading-memory tracker of this memory, extrapolated
  // to the epoch (0: the epoch's own uncompensated one). A reflector h away turns its fringe by
  // 4πh/λ per radian, so the LS attitude's error would enter the model (its multipath part is
  // slow: the uncompensated attitude's, even smoothed, left 72 % removed where 80 % was in
  // reach on the single-reflector scenario).
  double attitude_smoothing_s = 60.0;
  double gate_min_explained = 0.3;
  // The share's denominator has this floor added to the predicted deviation (dB, per antenna):
  // a prediction much weaker than it is not borne out by a noisy C/N0, nor worth a correction.
  double gate_floor_db = 0.3;
  int gate_min_samples = 10;
  // After a fit on a full window, a scheduled refit is replaced by a check of the model in use on
  // the samples since the last fit or check (at least 100): when it explains at least the share
  // it explained of its fit's held-out samples less `confirm_margin`, and `min_validation`, it is
  // kept as it is (confirmed), at most `max_confirmations` times in a row (0: every refit done).
  double confirm_margin = 0.05;
  int max_confirmations = 12;
  // A search for one more reflector that found none worth keeping, with a model of at least one,
  // is not repeated by the fits after it while they have as many reflectors and the model,
  // refined on their window, explains at least (1 − search_margin) of the share of its training
  // samples' de-trended C/N0 it explained then (negative: a search every fit). What the model
  // lacks shows as variance it leaves: a reflector new since, or seen only from the sky of the
  // new window, explaining a share v of it, lowers the model's share by that share times v.
  double search_margin = 0.01;
};

struct Reflector {
  enum class Kind : std::uint8_t { point, plane };
  Kind kind = Kind::point;
  // point: p; plane: the image of antenna 1, d_1 = −2 h_1 n.
  Eigen::Vector3d vector = Eigen::Vector3d::Zero();
  std::complex<double> coefficient{0.0, 0.0};
};
inline const char* to_string(Reflector::Kind k) {
  return k == Reflector::Kind::point ? "point" : "plane";
}

// One reflector's geometry prepared for the two antennas.
struct ReflectorGeometry {
  Reflector::Kind kind = Reflector::Kind::point;
  std::array<Eigen::Vector3d, 2> q{};   // point: p − r_a; plane: the normal n (both)
  std::array<double, 2> distance{};     // point: |p − r_a|; plane: h_a
  std::array<double, 2> gain_factor{};  // point: e^{γ u_za}
  bool valid = true;                    // plane: both heights > 0
  // Its basis at one direction for each antenna a (0: no ray): g e^{−j2πδ/λ}, with a point's
  // e^{−γ s_z} given (the same for every point and both antennas).
  std::array<std::complex<double>, 2> bases(const Eigen::Vector3d& s, double gamma,
                                            double point_weight) const;
  // The same basis's magnitudes g and extra paths δ (m) at each antenna; false: no ray (the
  // basis is zero).
  bool arguments(const Eigen::Vector3d& s, double gamma, double point_weight,
                 std::array<double, 2>& magnitude, std::array<double, 2>& delta) const;
};

// Inline: the batch gathers it for every direction and reflector.
inline bool ReflectorGeometry::arguments(const Eigen::Vector3d& s, double gamma,
                                         double point_weight, std::array<double, 2>& magnitude,
                                         std::array<double, 2>& delta) const {
  if (!valid) return false;
  if (kind == Reflector::Kind::point) {
    for (std::size_t a = 0; a < 2; ++a) {
      magnitude[a] = gain_factor[a] * point_weight;
      delta[a] = distance[a] - q[a].dot(s);
    }
    return true;
  }
  const double ns = q[0].dot(s);  // q[1] is the same normal
  if (ns <= 0.0) return false;
  // The ray arrives from s − 2 (n·s) n: its elevation's sine less the satellite's is −2 (n·s) n_z,
  // the same at both antennas.
  const double gain = std::exp(-2.0 * gamma * ns * q[0].z());
  for (std::size_t a = 0; a < 2; ++a) {
    magnitude[a] = gain;
    delta[a] = 2.0 * distance[a] * ns;
  }
  return true;
}

// Every basis of a few reflectors at many directions at once: their magnitudes and extra paths
// gathered, the phasors g e^{−j2πδ/λ} computed in one vectorised pass (the same operations in
// each lane as one at a time, numerics/sincos_cycles.hpp: the same bits as bases()), read back
// by direction. No allocation: the caller keeps one and fills it again.
class BasisBatch {
 public:
  static constexpr std::size_t kDirections = 32;
  static constexpr std::size_t kReflectors = 8;
  using Bases = std::array<std::array<std::complex<double>, 2>, kReflectors>;  // reflector, antenna
  // The bases of geometry[0 … reflectors − 1] at the directions direction(k), k < count ≤
  // kDirections; a point's e^{−γ s_z} from point_weight(k), asked only when there is a point.
  template <class Direction, class PointWeight>
  void compute(const ReflectorGeometry* geometry, std::size_t reflectors, double gamma,
               std::size_t count, const Direction& direction, const PointWeight& point_weight);
  template <class Direction>
  void compute(const ReflectorGeometry* geometry, std::size_t reflectors, double gamma,
               std::size_t count, const Direction& direction) {
    compute(geometry, reflectors, gamma, count, direction,
            [&](std::size_t k) { return std::exp(-gamma * direction(k).z()); });
  }
  const Bases& operator[](std::size_t k) const { return bases_[k]; }

 private:
  void finish(std::size_t count, std::size_t reflectors);
  static constexpr std::size_t kSlots = 2 * kDirections * kReflectors;
  std::array<double, kSlots> magnitude_{}, delta_{}, cycles_{}, re_{}, im_{};
  std::array<bool, kDirections * kReflectors> ray_{};
  std::array<Bases, kDirections> bases_{};
};

template <class Direction, class PointWeight>
void BasisBatch::compute(const ReflectorGeometry* geometry, std::size_t reflectors, double gamma,
                         std::size_t count, const Direction& direction,
                         const PointWeight& point_weight) {
  if (reflectors > kReflectors || count > kDirections)
    throw std::length_error("BasisBatch: more reflectors or directions than it holds");
  bool any_point = false;
  for (std::size_t i = 0; i < reflectors; ++i)
    any_point = any_point || geometry[i].kind == Reflector::Kind::point;
  for (std::size_t k = 0; k < count; ++k) {
    const Eigen::Vector3d& s = direction(k);
    const double weight = any_point ? point_weight(k) : 0.0;
    for (std::size_t i = 0; i < reflectors; ++i) {
      const std::size_t slot = k * reflectors + i;  // packed: the pass covers only these
      std::array<double, 2> magnitude{}, delta{};
      ray_[slot] = geometry[i].arguments(s, gamma, weight, magnitude, delta);
      magnitude_[2 * slot] = magnitude[0];
      magnitude_[2 * slot + 1] = magnitude[1];
      delta_[2 * slot] = delta[0];
      delta_[2 * slot + 1] = delta[1];
    }
  }
  finish(count, reflectors);
}

class ReflectorModel {
 public:
  ReflectorModel() = default;
  ReflectorModel(const Eigen::Vector3d& baseline_body, double gain_roll_off_db);
  void set(const std::vector<Reflector>& reflectors, const std::array<Eigen::Vector3d, 2>& trend);
  bool empty() const { return reflectors_.empty(); }
  const std::vector<Reflector>& reflectors() const { return reflectors_; }
  const std::array<Eigen::Vector3d, 2>& trend() const { return trend_; }
  ReflectorGeometry geometry(const Reflector& r) const;
  // w_a at a direction s (body frame, unit).
  std::array<std::complex<double>, 2> reflections(const Eigen::Vector3d& s) const;
  // The same at the directions direction(k), k < count ≤ BasisBatch::kDirections, into w[k],
  // the bases computed in one batch (the same bits).
  template <class Direction>
  void reflections(std::size_t count, const Direction& direction, BasisBatch& batch,
                   std::array<std::complex<double>, 2>* w) const {
    batch.compute(geometry_.data(), geometry_.size(), gamma_, count, direction);
    for (std::size_t k = 0; k < count; ++k) {
      w[k] = {};
      for (std::size_t i = 0; i < reflectors_.size(); ++i)
        for (std::size_t a = 0; a < 2; ++a) w[k][a] += reflectors_[i].coefficient * batch[k][i][a];
    }
  }
  // The direct signal's ln amplitude trend at antenna a (the trend's quadratic in 1 − s_z).
  double trend(std::size_t a, double s_z) const;
  double gamma() const { return gamma_; }
  const std::array<Eigen::Vector3d, 2>& antennas() const { return antennas_; }

 private:
  std::array<Eigen::Vector3d, 2> antennas_{};  // r_a from the baseline's midpoint
  double gamma_ = 0.0;                         // the roll-off in ln amplitude per unit sin
  std::vector<Reflector> reflectors_;
  std::vector<ReflectorGeometry> geometry_;
  bool any_point_ = false;  // a point among the reflectors (their e^{−γ s_z} needed)
  std::array<Eigen::Vector3d, 2> trend_{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
};

// What a fit found, for the summary.
struct ReflectorFitReport {
  double t_s = 0.0;
  int samples = 0;  // the window's (a check: the new ones), before fit_samples thins them
  int reflectors = 0;
  double training_explained = 0.0;
  double validation_explained = 0.0;
  bool published = false;
  // A check instead of a refit: `samples` the new samples, `validation_explained` the share of
  // their de-trended C/N0 the model in use explains; kept when `published` is false.
  bool confirmed = false;
  // Whether the fit searched for one more reflector (not with max_reflectors, nor while the
  // last search found none and the model explains as much as then: `search_margin`).
  bool searched = false;
  // The model in use after it (the new one if published, else the one before).
  std::array<Reflector, 8> model{};
  int model_reflectors = 0;
};

// The fit: a window of decimated samples, the greedy search and the gate.
class ReflectorFitter {
 public:
  ReflectorFitter(const ReflectorModelConfig& config, const ReflectorModel& prototype);
  // One epoch's observation: C/N0 in ln amplitude (ln 10 / 20 · dB) at each antenna.
  // (Inline, below: the compensator calls it for every satellite and epoch.)
  void add(double t_s, int prn, std::uint32_t pass, const Eigen::Vector3d& s_body,
           const std::array<double, 2>& ln_amplitude);
  // Fits the window; the model is set only when the gate passes.
  ReflectorFitReport fit(double t_s, ReflectorModel& model);
  // The share of the de-trended C/N0 variance (the model's own trend) the model explains,
  // 1 − Σ(y − trend − ln|1 + w|)² / Σ(y − trend)² (NaN when Σ(y − trend)² is zero): on at
  // most fit_samples of the kept samples after t_s (spread), and how many they are, all of them;
  // on the last fit's held-out samples (NaN when the last fit had none).
  double explained_after(const ReflectorModel& model, double t_s, int* samples) const;
  double held_out_explained(const ReflectorModel& model) const;

 private:
  struct Sample {
    double t_s;
    Eigen::Vector3d s;
    std::array<double, 2> y;
    int prn;
    std::uint32_t pass;
  };
  struct Accumulator {
    bool active = false;
    std::uint32_t pass = 0;
    int prn = 0;
    double t0 = 0.0, t_sum = 0.0;
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    std::array<double, 2> y{};
    int count = 0;
  };
  void flush(Accumulator& a);
  // The ring's samples in the order they came, as its two contiguous spans (not an index modulo
  // the ring's size per sample: a division each, 20,000 of them at LEO's settings).
  template <class Visit>
  void each_sample(const Visit& visit) const {
    const std::size_t first = std::min(ring_count_, ring_.size() - ring_start_);
    for (std::size_t i = 0; i < first; ++i) visit(ring_[ring_start_ + i]);
    for (std::size_t i = 0; i < ring_count_ - first; ++i) visit(ring_[i]);
  }
  using Bases = BasisBatch::Bases;
  // The bases of the samples ordered_[first … first + count − 1] (count ≤
  // BasisBatch::kDirections) into batch_.
  void sample_bases(const std::vector<ReflectorGeometry>& geometry, std::size_t first,
                    std::size_t count) const;
  std::complex<double> regressors(const Bases& b, std::size_t reflectors,
                                  const std::vector<Reflector>* at, std::size_t a, const Sample& s,
                                  Eigen::VectorXd& x) const;
  // The least squares over the given samples for the reflectors' geometry: the coefficients
  // and the trend, and the sum of squares left; false when singular.
  bool solve(const std::vector<Reflector>& reflectors, std::size_t begin, std::size_t end,
             std::vector<Reflector>* coefficients_out, std::array<Eigen::Vector3d, 2>* trend_out,
             double* rss) const;
  bool polish(std::vector<Reflector>& reflectors, std::array<Eigen::Vector3d, 2>& trend,
              std::size_t end, int iterations) const;
  // The exact model's sum of squares, y − trend − ln|1 + w|.
  double sum_of_squares(const ReflectorModel& model, std::size_t begin, std::size_t end) const;
  struct Candidate {
    bool found = false;
    double score = 0.0;
    Reflector reflector;
  };
  void matched_filter(std::size_t a, const Eigen::Vector3d& center, double step, int n_side,
                      const std::vector<std::size_t>& segment_starts, std::vector<float>& power);
  std::vector<Candidate> best_candidates(const ReflectorModel& fitted,
                                         const std::array<Eigen::Vector3d, 2>& center, double step,
                                         const std::array<int, 2>& n_side, int kinds,
                                         std::size_t count);
  bool discover(const ReflectorModel& fitted, std::size_t end, Reflector& candidate);
  void refine(std::vector<Reflector>& reflectors, std::size_t index, std::size_t end);

  ReflectorModelConfig config_;
  ReflectorModel prototype_;
  std::vector<Accumulator> accumulators_;  // by PRN
  std::vector<Sample> ring_;
  std::size_t ring_start_ = 0, ring_count_ = 0;
  std::vector<Sample> ordered_;  // the window in time order, for a fit
  // The discovery's work space: the samples it uses (indices into ordered_), their residuals,
  // one cube's sums and each antenna's powers.
  std::vector<std::size_t> selected_;
  std::array<std::vector<double>, 2> residual_;
  std::vector<float> grid_re_, grid_im_;
  std::array<std::vector<float>, 2> power_;
  std::array<std::vector<float>, 3> axis_re_, axis_im_;
  // The selected samples' axis phasors at a cube's first cell and their turn per step (three
  // each, by sample), for the corner and the step they were computed at (NaN: none).
  std::vector<std::complex<double>> first_, turn_;
  Eigen::Vector3d first_corner_ =
      Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  double turn_step_ = std::numeric_limits<double>::quiet_NaN();
  // The matched filter's samples added to the cube a block at a time (add_to_cube()).
  static constexpr std::size_t kCubeBlock = 8;
  std::vector<float> block_ax_re_, block_ax_im_, block_yz_re_, block_yz_im_;
  // The cells' scores best_candidates() ranks, by kind (points, planes), the reflector kept as
  // its cell of antenna 1's cube (a record a quarter the size of a candidate's; the best 1,024
  // kept each time a kind's list reaches 4,096, the whole cube on the rare rescore).
  struct Scored {
    double score;
    std::uint32_t cell;
  };
  std::array<std::vector<Scored>, 2> scored_;
  std::array<std::vector<long>, 3> point_cells_;  // best_candidates()' antenna-2 point lookups
  // The refinement's held regressor rows (each sample and antenna), e^{−γ s_z} per sample.
  std::vector<double> held_rows_;
  std::vector<double> point_weight_;
  std::vector<std::size_t> refine_index_;     // the samples it uses
  mutable std::vector<std::size_t> thinned_;  // a fit's or a check's samples (fit_samples)
  // The bases of a chunk of samples (scratch: const members fill it too).
  mutable BasisBatch batch_;
  // The last fit's held-out samples in ordered_ (empty: none).
  std::size_t holdout_begin_ = 0, holdout_end_ = 0;
  // The last search that found nothing: the reflectors the model had then and the share of the
  // training samples' de-trended variance it explained (none: searched_none_ false).
  bool searched_none_ = false;
  std::size_t searched_reflectors_ = 0;
  double searched_share_ = 0.0;
};

inline void ReflectorFitter::add(double t_s, int prn, std::uint32_t pass,
                                 const Eigen::Vector3d& s_body, const std::array<double, 2>& y) {
  if (prn < 0 || static_cast<std::size_t>(prn) >= accumulators_.size()) return;
  if (!std::isfinite(y[0]) || !std::isfinite(y[1]) || !s_body.allFinite()) return;
  Accumulator& a = accumulators_[static_cast<std::size_t>(prn)];
  // A new pass drops the part-filled sample (its C/N0 may have jumped with the new lock).
  if (a.active && a.pass != pass) {
    a.count = 0;
    a.active = false;
  }
  if (a.active && t_s - a.t0 >= config_.decimation_s - 1e-6) flush(a);
  // A new sample, field by field (a whole-struct store read back at once field by field cost
  // 0.7 % of the epoch between the fits).
  if (!a.active) {
    a.active = true;
    a.pass = pass;
    a.prn = prn;
    a.t0 = t_s;
    a.t_sum = 0.0;
    a.s.setZero();
    a.y = {0.0, 0.0};
    a.count = 0;
  }
  a.t_sum += t_s;
  a.s += s_body;
  a.y[0] += y[0];
  a.y[1] += y[1];
  ++a.count;
}

// A fading-memory (discounted least squares) α-β tracker of an angle: α = 1 − ζ², β = (1 − ζ)²,
// ζ = e^{−Δt/T}; no lag on a ramp. Restarts after a gap of more than 10 T.
class AngleTracker {
 public:
  explicit AngleTracker(double memory_s) : memory_s_(memory_s) {}
  double update(double t_s, double angle_rad);
  // The angle extrapolated to t_s (`fallback` before the first update or after a gap).
  double predict(double t_s, double fallback) const;

 private:
  double memory_s_;
  bool started_ = false;
  double t_s_ = 0.0, angle_ = 0.0, rate_ = 0.0;
  double zeta_dt_ = -1.0, zeta_ = 0.0;  // the last interval and its e^{−Δt/T}
};

// What the compensator made of one observation this epoch.
struct ReflectorPrediction {
  bool modelled = false;  // a model is published
  // C/N0 less the model's direct-signal trend, and the model's reflections there, in ln
  // amplitude (what the compensator computes with), and in dB for the outputs (divided when
  // asked: not on every epoch's path).
  std::array<double, 2> deviation{};
  std::array<double, 2> model{};
  double deviation_db(std::size_t a) const { return deviation[a] / kLnAmplitudePerDb; }
  double model_db(std::size_t a) const { return model[a] / kLnAmplitudePerDb; }
  // The per-satellite gate: the share of its predicted C/N0 power the prediction accounts
  // for, and whether it abstained (no correction).
  double gate_explained = 0.0;
  bool abstained = true;
  double correction_cycles = 0.0;  // the predicted differential phase error (0: none)
};

// The compensator the solver calls each epoch: the fitter fed, the model refitted on its
// schedule, and each used observation corrected where its satellite's gate is open.
class ReflectorCompensator {
 public:
  ReflectorCompensator(const ReflectorModelConfig& config, const Eigen::Vector3d& baseline_body);
  // Directions in the body frame (at the attitude before compensation), index for index with
  // the record; returns the number corrected.
  int update(double t_s, const GpsMeasurements& gps,
             const std::array<Eigen::Vector3d, kMaxTrackedSatellites>& s_body,
             const std::array<bool, kMaxTrackedSatellites>& used,
             std::array<ReflectorPrediction, kMaxTrackedSatellites>& out);
  const std::vector<ReflectorFitReport>& fits() const { return fits_; }
  const ReflectorModel& model() const { return model_; }

 private:
  struct Gate {
    bool tracking = false;
    std::uint32_t pass = 0;
    double last_t_s = 0.0;
    int samples = 0;
    // Exponentially weighted powers per antenna: the C/N0 deviation, what the model leaves of it,
    // the model's own.
    std::array<double, 2> raw{}, residual{}, predicted{};
  };
  bool confirm(double t_s);
  void record(ReflectorFitReport report);
  ReflectorModelConfig config_;
  ReflectorModel model_;
  ReflectorFitter fitter_;
  std::vector<Gate> gates_;                 // by PRN
  double gate_floor_;                       // the gate's floor, (gate_floor_db in ln amplitude)²
  double weight_dt_ = -1.0, weight_ = 0.0;  // the gates' last interval and its weight
  bool started_ = false;
  double start_s_ = 0.0;
  double next_fit_s_ = 0.0, interval_s_ = 0.0;
  // The confirmations: in a row, the model's held-out share at its last fit, the last fit's
  // time and the last fit's or check's.
  int confirmations_ = 0;
  double reference_explained_ = 0.0;
  double last_fit_s_ = 0.0, last_check_s_ = 0.0;
  std::vector<ReflectorFitReport> fits_;
  // The epoch's reflections, the bases computed in one batch (every tracked satellite in one).
  static_assert(kMaxTrackedSatellites <= BasisBatch::kDirections);
  BasisBatch batch_;
  std::array<std::array<std::complex<double>, 2>, kMaxTrackedSatellites> w_{};
  // The epoch's satellites past the null check: index, gate weight, |1 + w_a|².
  struct Gated {
    std::size_t index = 0;
    double weight = 0.0;
    std::array<double, 2> power{};
  };
  std::array<Gated, kMaxTrackedSatellites> gated_{};
  // The epoch's corrected satellites: z_1 z̄_2 (real, imaginary parts), its argument, the index.
  std::array<double, kMaxTrackedSatellites> product_re_{}, product_im_{}, argument_{};
  std::array<std::size_t, kMaxTrackedSatellites> corrected_index_{};
};

}  // namespace gpsatt
