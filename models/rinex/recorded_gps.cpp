#include "models/rinex/recorded_gps.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "models/frames.hpp"
#include "models/gps/gps_constants.hpp"

namespace gpsatt {
namespace {

double seconds_between(int week_a, double tow_a, int week_b, double tow_b) {
  return (week_b - week_a) * kSecondsPerWeek + (tow_b - tow_a);
}

}  // namespace

std::shared_ptr<const RecordedGpsData> load_recorded_gps(const RecordedGpsParams& params) {
  auto data = std::make_shared<RecordedGpsData>();
  data->params = params;
  data->base = read_rinex_obs(params.base_path, params.codes);
  data->rover = read_rinex_obs(params.rover_path, params.codes);
  data->nav = read_rinex_nav(params.nav_path);

  // The common epochs, by a merge of the two time-ordered lists (equal within 1 µs).
  const auto& b = data->base.epochs;
  const auto& r = data->rover.epochs;
  std::size_t i = 0, k = 0;
  while (i < b.size() && k < r.size()) {
    const double d = seconds_between(b[i].week, b[i].tow_s, r[k].week, r[k].tow_s);
    if (std::abs(d) < 1e-6) {
      data->common.push_back({static_cast<int>(i), static_cast<int>(k)});
      ++i;
      ++k;
    } else if (d > 0) {
      ++i;  // the rover's epoch is later
    } else {
      ++k;
    }
  }
  if (data->common.empty()) {
    const int line = r.empty() ? data->rover.header.header_lines : r.front().line;
    throw DataFileError(params.rover_path + ":" + std::to_string(line) +
                        ": error: no epoch in common with " + params.base_path + " (" +
                        std::to_string(b.size()) + " and " + std::to_string(r.size()) +
                        " epochs): the two files must record the same times");
  }
  const RinexObsEpoch& first = b[static_cast<std::size_t>(data->common.front()[0])];
  const RinexObsEpoch& last = b[static_cast<std::size_t>(data->common.back()[0])];
  data->start_week = first.week;
  data->start_tow_s = first.tow_s;
  data->span_s = seconds_between(first.week, first.tow_s, last.week, last.tow_s);
  data->interval_s = 0.0;
  for (std::size_t n = 1; n < data->common.size(); ++n) {
    const RinexObsEpoch& p = b[static_cast<std::size_t>(data->common[n - 1][0])];
    const RinexObsEpoch& q = b[static_cast<std::size_t>(data->common[n][0])];
    const double d = seconds_between(p.week, p.tow_s, q.week, q.tow_s);
    if (data->interval_s == 0.0 || d < data->interval_s) data->interval_s = d;
  }

  data->base_position_ecef_m = params.base_position_ecef_m.norm() > 0.0
                                   ? params.base_position_ecef_m
                                   : data->base.header.approx_position_ecef_m;
  if (data->base_position_ecef_m.norm() < 6.0e6 || data->base_position_ecef_m.norm() > 7.0e6) {
    throw DataFileError(params.base_path +
                        ": error: the header's APPROX POSITION XYZ is missing or not near the "
                        "Earth's surface; give the base antenna's position "
                        "(gps.rinex.base_position_ecef_m)");
  }

  // Some satellite observed must have an ephemeris.
  bool any = false;
  for (const RinexSatelliteObs& o : first.gps) {
    any = any || select_ephemeris(data->nav, o.prn, first.week, first.tow_s) != nullptr;
  }
  if (!any) {
    throw DataFileError(params.nav_path +
                        ": error: no healthy GPS ephemeris within 4 h for any satellite of " +
                        params.base_path + "'s first common epoch (line " +
                        std::to_string(first.line) + "): is it the navigation file of that day?");
  }
  const auto has_snr = [](const RinexObservations& f, const std::string& code) {
    return std::find(f.header.gps_types.begin(), f.header.gps_types.end(), code) !=
           f.header.gps_types.end();
  };
  data->has_snr = has_snr(data->base, params.codes.snr) && has_snr(data->rover, params.codes.snr);
  return data;
}

RecordedGpsSource::RecordedGpsSource(std::shared_ptr<const RecordedGpsData> data,
                                     double elevation_mask_rad, int channels)
    : data_(std::move(data)), mask_rad_(elevation_mask_rad), channels_(channels) {
  const GroundSiteParams site = ecef_to_geodetic(data_->base_position_ecef_m);
  enu_from_ecef_ = enu_from_ecef(site.latitude_rad, site.longitude_rad);
  candidates_.reserve(64);
  elevations_.reserve(64);
}

void RecordedGpsSource::measure(TimeNs t_ns, GpsMeasurements& out) {
  out.count = 0;
  const auto& common = data_->common;
  const auto& base_epochs = data_->base.epochs;
  const double t_s = to_seconds(t_ns);
  // The common epoch at t, if any (epochs run forward: the index only advances).
  const auto time_of = [&](std::size_t n) {
    const RinexObsEpoch& e = base_epochs[static_cast<std::size_t>(common[n][0])];
    return seconds_between(data_->start_week, data_->start_tow_s, e.week, e.tow_s);
  };
  // Epochs passed over (a sample time of several intervals) pass on their loss-of-lock flags.
  while (next_ < common.size() && time_of(next_) < t_s - 1e-6) {
    for (const RinexObsEpoch* e :
         {&base_epochs[static_cast<std::size_t>(common[next_][0])],
          &data_->rover.epochs[static_cast<std::size_t>(common[next_][1])]}) {
      for (const RinexSatelliteObs& o : e->gps)
        if (o.prn >= 1 && o.prn <= 32 && ((o.phase_lli & 1) != 0 || e->flag == 1))
          tracks_[static_cast<std::size_t>(o.prn)].lli_pending = true;
    }
    ++next_;
  }
  if (next_ >= common.size() || std::abs(time_of(next_) - t_s) > 1e-6) {
    ++counts_.missing_epochs;
    for (Track& track : tracks_) track.present = false;
    return;
  }
  const RinexObsEpoch& base = base_epochs[static_cast<std::size_t>(common[next_][0])];
  const RinexObsEpoch& rover = data_->rover.epochs[static_cast<std::size_t>(common[next_][1])];
  ++next_;
  ++counts_.epochs;

  // A power failure before this epoch (flag 1 in either file): every pass starts again.
  if (base.flag == 1 || rover.flag == 1) {
    for (Track& track : tracks_) track.present = false;
    ++counts_.power_failures;
  }
  std::array<bool, 33> present_now{};
  candidates_.clear();
  for (const RinexSatelliteObs& ob : base.gps) {
    if (ob.prn < 1 || ob.prn > 32) continue;
    const auto it = std::find_if(rover.gps.begin(), rover.gps.end(),
                                 [&](const RinexSatelliteObs& o) { return o.prn == ob.prn; });
    if (it == rover.gps.end()) continue;
    const RinexSatelliteObs& orv = *it;
    if (!std::isfinite(ob.phase_cycles) || !std::isfinite(orv.phase_cycles)) {
      ++counts_.without_phase;
      continue;
    }
    // Where the files carry signal strength, a satellite without it this epoch is left out
    // rather than given 0 dB-Hz (the SNR technique would take that for a deep fade).
    if (data_->has_snr && !(std::isfinite(ob.snr_dbhz) && std::isfinite(orv.snr_dbhz))) {
      ++counts_.without_snr;
      continue;
    }
    const BroadcastEphemeris* eph = select_ephemeris(data_->nav, ob.prn, base.week, base.tow_s);
    if (eph == nullptr) {
      ++counts_.without_ephemeris;
      continue;
    }
    // The time of transmission and the satellite there, in the ECEF frame of reception.
    // A pseudorange is used where it is one of a GPS satellite seen from near the ground (a
    // blank, or the 0.000 some writers put for none, is not).
    const auto plausible = [](double c) { return std::isfinite(c) && c > 1.5e7 && c < 3.0e7; };
    const double travel_s =
        plausible(ob.pseudorange_m) ? ob.pseudorange_m / kSpeedOfLightMps : 0.075;
    double tow = base.tow_s - travel_s;
    int week = base.week;
    if (tow < 0.0) {
      tow += kSecondsPerWeek;
      --week;
    }
    const Eigen::Vector3d sat = broadcast_position_ecef(*eph, week, tow);
    const double turn = kEarthRotationRate * travel_s;
    const Eigen::Vector3d sat_rx(std::cos(turn) * sat.x() + std::sin(turn) * sat.y(),
                                 -std::sin(turn) * sat.x() + std::cos(turn) * sat.y(), sat.z());
    const Eigen::Vector3d los_ecef = (sat_rx - data_->base_position_ecef_m).normalized();
    const Eigen::Vector3d los = enu_from_ecef_ * los_ecef;
    const double elevation = elevation_of(los);
    if (elevation < mask_rad_) {
      ++counts_.below_mask;
      continue;
    }
    present_now[static_cast<std::size_t>(ob.prn)] = true;
    Track& track = tracks_[static_cast<std::size_t>(ob.prn)];
    // The record's phase has the opposite sign to RINEX's (which grows with the range): its
    // antenna 1 − antenna 2 is L_rover − L_base.
    const double raw = orv.phase_cycles - ob.phase_cycles;
    const bool lli = ((ob.phase_lli | orv.phase_lli) & 1) != 0 || track.lli_pending;
    track.lli_pending = false;
    if (!track.present || lli) {
      if (track.present && lli) ++counts_.lli_restarts;
      ++track.pass;
      track.offset_cycles = std::nearbyint(raw);
    }
    Candidate c;
    c.observation.prn = ob.prn;
    c.observation.pass = track.pass;
    c.observation.line_of_sight = los;
    c.observation.differential_phase_cycles = raw - track.offset_cycles;
    c.observation.cn0_dbhz = {std::isfinite(ob.snr_dbhz) ? ob.snr_dbhz : 0.0,
                              std::isfinite(orv.snr_dbhz) ? orv.snr_dbhz : 0.0};
    c.elevation = elevation;
    if (data_->params.separate_clocks) {
      // ρ̇ of a static receiver: the satellite's velocity (a central difference over ±0.5 s,
      // to far below a mm/s) along the line of sight.
      const Eigen::Vector3d ahead = broadcast_position_ecef(*eph, week, tow + 0.5);
      const Eigen::Vector3d behind = broadcast_position_ecef(*eph, week, tow - 0.5);
      c.range_rate_mps = (ahead - behind).dot(los_ecef);
      c.code_difference_m = plausible(ob.pseudorange_m) && plausible(orv.pseudorange_m)
                                ? ob.pseudorange_m - orv.pseudorange_m
                                : std::numeric_limits<double>::quiet_NaN();
    }
    candidates_.push_back(c);
  }
  if (data_->params.separate_clocks && !candidates_.empty()) {
    // Δt = the median of the code single differences / c (their b·s is under a metre: 3 ns).
    std::array<double, 64> codes{};
    std::size_t n = 0;
    for (const Candidate& c : candidates_)
      if (std::isfinite(c.code_difference_m) && n < codes.size()) codes[n++] = c.code_difference_m;
    if (n == 0) ++counts_.without_clock_difference;
    if (n > 0) {
      std::nth_element(codes.begin(), codes.begin() + static_cast<long>(n / 2),
                       codes.begin() + static_cast<long>(n));
      const double dt_s = codes[n / 2] / kSpeedOfLightMps;
      counts_.max_clock_difference_s = std::max(counts_.max_clock_difference_s, std::abs(dt_s));
      // The rover sampled Δt = dt_base − dt_rover later in true time than the base: its range
      // there is longer by ρ̇ Δt, which L_rover − L_base holds and the geometry does not.
      for (Candidate& c : candidates_)
        c.observation.differential_phase_cycles -= c.range_rate_mps * dt_s / kL1WavelengthM;
    }
  }
  for (std::size_t prn = 0; prn < tracks_.size(); ++prn) tracks_[prn].present = present_now[prn];
  // The highest `channels`, kept in the file's order.
  const auto channels = static_cast<std::size_t>(std::min(channels_, kMaxTrackedSatellites));
  if (candidates_.size() > channels) {
    std::vector<double>& elevations = elevations_;  // reserved once
    elevations.clear();
    for (const Candidate& c : candidates_) elevations.push_back(c.elevation);
    std::nth_element(elevations.begin(), elevations.begin() + static_cast<long>(channels - 1),
                     elevations.end(), std::greater<>());
    const double lowest_kept = elevations[channels - 1];
    for (const Candidate& c : candidates_) {
      if (c.elevation >= lowest_kept && out.count < static_cast<int>(channels)) {
        out.observations[static_cast<std::size_t>(out.count++)] = c.observation;
      } else {
        ++counts_.over_channels;
        tracks_[static_cast<std::size_t>(c.observation.prn)].present = false;
      }
    }
  } else {
    for (const Candidate& c : candidates_)
      out.observations[static_cast<std::size_t>(out.count++)] = c.observation;
  }
  counts_.observations += out.count;
}

}  // namespace gpsatt
