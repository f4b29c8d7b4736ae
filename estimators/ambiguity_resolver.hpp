// Receiver software: the integer ambiguities of the differential carrier phases, kept per
// satellite across its pass.
//
// The single-axis search. The attitude has one degree of freedom (θ about the mount's y axis)
// and the baseline length is known, so a one-dimensional search over θ is exhaustive: for each
// θ on a grid, the phases predicted by b(θ)·s/λ are compared with the measured ones modulo one
// cycle; the best minimum is refined by Gauss–Newton and accepted only if its residuals are
// small and the second-best minimum is clearly worse (ratio test). It needs no prior (a cold
// start every epoch is possible); a window about an a-priori attitude is an option, trusted as
// a prior (a best minimum on its edge is rejected). LAMBDA would solve the general 3-D problem
// but needs a float solution from several epochs; the length-constrained 3-D search is larger
// than needed.
//
// Fixes are kept across a pass, and lost with it. Cycle slips are looked for twice: before a
// solution can absorb them, a fixed residual against the previous attitude that jumps away from
// the others' median loses its fix; after it, a fixed residual beyond the threshold does. A new
// satellite is fixed from the current attitude when its phase fits it well.
#pragma once

#include <array>
#include <cstdint>

#include "models/measurement_record.hpp"
#include "numerics/sincos_cycles.hpp"  // SinCos

namespace gpsatt {

struct AmbiguityConfig {
  bool search_every_epoch = false;  // true: cold start each epoch (to measure success rates)
  // The a-priori attitude and the half width of the search about it (π: the whole circle).
  double search_center_rad = 0.0;
  double search_half_width_rad = 3.14159265358979323846;
  double grid_step_rad = 0.25 * 3.14159265358979323846 / 180.0;
  double max_residual_rms_cycles = 0.1;
  double ratio_threshold = 3.0;  // second-best cost over best cost
  int min_satellites = 4;        // for a cold fix
  double slip_threshold_cycles = 0.25;
  double new_fix_threshold_cycles = 0.15;
  // Two receivers with their own clocks: every single difference carries their clock
  // difference, a common offset that changes each epoch by far more than a cycle. The search
  // then estimates it at each θ (the circular mean of the wrapped residuals), which is the
  // between-satellite (double) difference in disguise; the LS takes it as its bias unknown.
  bool common_offset = false;
};

// The predicted phase of one satellite as a function of θ: a cos θ + b sin θ + c (cycles).
struct PhaseModel {
  double a = 0.0, b = 0.0, c = 0.0;
  double at(double cos_t, double sin_t) const { return a * cos_t + b * sin_t + c; }
  double rate(double cos_t, double sin_t) const { return -a * sin_t + b * cos_t; }
};

// Per observation of a record, index for index.
template <class T>
using PerObservation = std::array<T, kMaxTrackedSatellites>;

// The fixes by PRN, each for one pass of its satellite. The phase models and the phases are
// the record's, index for index; a phase "fixed" is Δφ + m − bias, m the fix's integer.
class AmbiguityResolver {
 public:
  explicit AmbiguityResolver(const AmbiguityConfig& config) : config_(config) {}

  // The fixes of satellites the record no longer holds are gone.
  void forget_absent(const GpsMeasurements& gps);
  void forget_all();
  // Each observation's fix of its pass (else none, integer 0) and its phase Δφ + m − bias (m
  // the integer its PRN last had, of whatever pass); returns the number fixed.
  int load(const GpsMeasurements& gps, double bias, PerObservation<bool>& fixed,
           PerObservation<std::int64_t>& integer, PerObservation<double>& phase_cycles) const;
  // A slip before the solution can absorb it (a bias unknown or the 3-D baseline would take
  // part of a jump): each fixed residual against the previous epoch's attitude, less their
  // median (a common change, such as the bias), must stay within the threshold; the attitude
  // itself moves far less than a cycle in one epoch. Returns whether a fix was lost.
  // (The attitudes are given by their cosine and sine, which the caller has at hand.)
  bool forget_jumps(const GpsMeasurements& gps, const PerObservation<PhaseModel>& models,
                    SinCos previous_attitude, const PerObservation<bool>& fixed,
                    const PerObservation<double>& phase_cycles);
  // A slip after the solution: a fixed residual at θ beyond the threshold loses its fix.
  bool forget_slips(const GpsMeasurements& gps, const PerObservation<PhaseModel>& models,
                    SinCos attitude, const PerObservation<bool>& fixed,
                    const PerObservation<double>& phase_cycles);
  // The cold start: the full single-axis search, fixing every observation at the θ found
  // (false, and nothing fixed, when the search refuses).
  bool cold_search(const GpsMeasurements& gps, const PerObservation<PhaseModel>& models,
                   double bias, double& theta);
  // Observations without a fix join at θ when they fit it well; returns whether any did.
  bool fix_new(const GpsMeasurements& gps, const PerObservation<PhaseModel>& models, double bias,
               SinCos attitude, const PerObservation<bool>& fixed);

 private:
  struct Fix {
    bool fixed = false;
    std::uint32_t pass = 0;
    std::int64_t integer = 0;
  };
  // Loses the fixes whose residual at θ, less their median where asked, exceeds the threshold.
  bool forget_beyond(const GpsMeasurements& gps, const PerObservation<PhaseModel>& models,
                     SinCos attitude, const PerObservation<bool>& fixed,
                     const PerObservation<double>& phase_cycles, bool less_median);

  AmbiguityConfig config_;
  std::array<Fix, 33> fixes_{};  // by PRN
};

}  // namespace gpsatt
