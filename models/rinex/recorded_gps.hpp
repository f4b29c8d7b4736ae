// Recorded GPS data as the measurement source: two receivers' (or one receiver's two antennas')
// RINEX 3 observation files and a navigation file, turned into the same MeasurementRecord the
// receiver model fills, so that the receiver software under test runs unchanged on them.
//
// Per epoch common to both files and per GPS satellite both report with a carrier phase:
//   - the line of sight, in ENU at the base antenna, from the broadcast ephemeris at the time
//     of transmission (the epoch less the pseudorange's travel time, 75 ms without one), turned
//     by the Earth's rotation over the travel time (Sagnac), from the base's position;
//   - the differential phase Δφ = L_rover − L_base (cycles: the record's phase is −ρ/λ where
//     RINEX's is +ρ/λ, so that antenna 1 − antenna 2 is b·s/λ with b = r₁ − r₂, as the receiver
//     model has it), which is b·s/λ plus an integer,
//     the multipath and noise, and with two receivers their clock difference c(dt₂ − dt₁)/λ,
//     common to all satellites of the epoch (the software then estimates it each epoch).
//     A whole number of cycles, fixed per pass, is taken out so that the values stay small;
//   - the C/N0 of each antenna from the signal-strength code (0 where the file has none).
// A pass ends where either file loses the satellite or sets its phase's LLI bit 0 (loss of
// lock, a possible cycle slip), and every pass at an epoch of flag 1 (a power failure): the
// software resolves the ambiguities afresh. The two files' epochs are matched, and the run's
// sample epochs found among them, within 1 µs: receivers whose epochs are tagged on clocks
// they do not steer (sub-millisecond offsets between the files) are not matched. Satellites below
// the elevation mask or without a healthy ephemeris within 4 h are left out; of the rest the
// highest `channels` are kept.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "models/gps/ephemeris.hpp"
#include "models/measurement_record.hpp"
#include "models/rinex/rinex_obs.hpp"

namespace gpsatt {

struct RecordedGpsParams {
  std::string base_path, rover_path, nav_path;
  RinexCodes codes;
  // Given (non-zero), else the base file's APPROX POSITION XYZ.
  Eigen::Vector3d base_position_ecef_m = Eigen::Vector3d::Zero();
  // Two receivers: their clocks differ by Δt (from the pseudoranges' single difference), so
  // they sampled each satellite Δt apart and the single difference holds ρ̇ Δt / λ, which
  // differs from satellite to satellite (800 m/s × 0.5 ms is 2 cycles); it is taken out, ρ̇
  // from the ephemeris. The common part c Δt / λ stays, for the software's epoch bias.
  bool separate_clocks = true;
};

// The files, read and matched once (at scenario load, so that their errors come before any
// run), shared by every run of a campaign.
struct RecordedGpsData {
  RecordedGpsParams params;
  RinexObservations base, rover;
  RinexNavigation nav;
  // The epochs both files hold, in time order: indices into base.epochs and rover.epochs.
  std::vector<std::array<int, 2>> common;
  int start_week = 0;
  double start_tow_s = 0.0;  // the first common epoch
  double interval_s = 0.0;   // the smallest spacing of common epochs
  double span_s = 0.0;       // last common epoch − first
  Eigen::Vector3d base_position_ecef_m = Eigen::Vector3d::Zero();
  bool has_snr = false;  // both files carry the signal-strength code
};

// Reads and matches the files; DataFileError ("file:line: error: ...") when they cannot be
// used: unreadable, not RINEX 3, without the codes, no common epochs, no ephemeris for any
// satellite observed, no position for the base.
std::shared_ptr<const RecordedGpsData> load_recorded_gps(const RecordedGpsParams& params);

// What the source did with the satellites it saw, over a run.
struct RecordedGpsCounts {
  std::int64_t epochs = 0;          // common epochs replayed
  std::int64_t missing_epochs = 0;  // sample epochs that neither file pair holds
  std::int64_t observations = 0;    // put into records
  std::int64_t below_mask = 0;
  std::int64_t without_ephemeris = 0;  // observed, but no healthy record within 4 h
  std::int64_t without_phase = 0;      // in both files, but a phase missing in one
  std::int64_t over_channels = 0;
  std::int64_t lli_restarts = 0;              // passes restarted by an LLI flag
  std::int64_t power_failures = 0;            // epochs of flag 1: every pass restarted
  std::int64_t without_snr = 0;               // the files carry S1C, this satellite had none
  std::int64_t without_clock_difference = 0;  // separate clocks, no pseudorange pair
  double max_clock_difference_s = 0.0;        // |Δt| of separate receivers, the largest seen
};

class RecordedGpsSource {
 public:
  // Satellites below the mask (rad) are left out, and of the rest the highest `channels`.
  RecordedGpsSource(std::shared_ptr<const RecordedGpsData> data, double elevation_mask_rad,
                    int channels);

  // The record at scenario time t (t = 0 at the first common epoch): empty where the files
  // hold no common epoch at that time.
  void measure(TimeNs t_ns, GpsMeasurements& out);
  const RecordedGpsCounts& counts() const { return counts_; }

 private:
  struct Track {
    bool present = false;  // in the previous common epoch's record
    std::uint32_t pass = 0;
    double offset_cycles = 0.0;  // the whole cycles taken out over this pass
    bool lli_pending = false;    // a loss of lock in an epoch the samples passed over
  };
  struct Candidate {
    GpsObservation observation;
    double elevation = 0.0;
    double range_rate_mps = 0.0;
    double code_difference_m = 0.0;  // C_base − C_rover (NaN without both)
  };

  std::shared_ptr<const RecordedGpsData> data_;
  double mask_rad_;
  int channels_;
  Eigen::Matrix3d enu_from_ecef_;
  std::size_t next_ = 0;  // the next common epoch
  std::array<Track, 33> tracks_{};
  std::vector<Candidate> candidates_;  // reserved once
  std::vector<double> elevations_;     // likewise
  RecordedGpsCounts counts_;
};

}  // namespace gpsatt
