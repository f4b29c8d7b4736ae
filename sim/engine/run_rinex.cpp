#include "sim/engine/run_rinex.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "models/gps/broadcast.hpp"
#include "models/gps/gps_constants.hpp"
#include "models/gps/gps_time.hpp"

namespace gpsatt {
namespace {

constexpr std::int64_t kNsPerDay = 86400 * kNanosecondsPerSecond;
// RTKLIB takes a broadcast record for 2 h either side of its toe (MAXDTOE): one record per
// satellite every 2 h keeps every epoch within 1 h of one.
constexpr std::int64_t kRecordSpacingS = 7200;

struct Calendar {
  int year, month, day, hour, minute;
  double second;
};

// GPS time (no leap seconds) as a calendar date, from ns since 1980-01-06 00:00:00.
Calendar calendar_of(std::int64_t gps_ns) {
  using namespace std::chrono;
  const std::int64_t days = gps_ns / kNsPerDay;
  const std::int64_t in_day = gps_ns % kNsPerDay;
  const year_month_day ymd{sys_days(year{1980} / 1 / 6) + std::chrono::days(days)};
  const std::int64_t s = in_day / kNanosecondsPerSecond;
  return {static_cast<int>(ymd.year()),
          static_cast<int>(static_cast<unsigned>(ymd.month())),
          static_cast<int>(static_cast<unsigned>(ymd.day())),
          static_cast<int>(s / 3600),
          static_cast<int>(s / 60 % 60),
          static_cast<double>(s % 60) + static_cast<double>(in_day % kNanosecondsPerSecond) / 1e9};
}

std::int64_t start_ns(const Scenario& s) {
  return static_cast<std::int64_t>(s.gps.start_week) * 604800 * kNanosecondsPerSecond +
         std::llround(s.gps.start_tow_s * 1e9);
}

// A header line: the content padded to 60 columns, then the label.
std::string header(const std::string& content, const char* label) {
  std::string line = content.substr(0, 60);
  line.resize(60, ' ');
  return line + label + "\n";
}

std::string fields(const char* format, auto... values) {
  char text[128];
  std::snprintf(text, sizeof text, format, values...);
  return text;
}

std::string program_line(const Scenario& s) {
  const Calendar c = calendar_of(start_ns(s));
  // The scenario's start, not the wall clock: the files are reproduced bit for bit.
  return header(
      fields("%-20s%-20s%04d%02d%02d %02d%02d%02d GPS", "gpsatt " GPSATT_VERSION, "gpsatt", c.year,
             c.month, c.day, c.hour, c.minute, static_cast<int>(c.second)),
      "PGM / RUN BY / DATE");
}

std::string time_line(std::int64_t gps_ns, const char* label) {
  const Calendar c = calendar_of(gps_ns);
  return header(
      fields("%6d%6d%6d%6d%6d%13.7f     GPS", c.year, c.month, c.day, c.hour, c.minute, c.second),
      label);
}

int leap_seconds(const Scenario& s) {
  const double gps = static_cast<double>(start_ns(s)) / 1e9;
  const int first = gps_minus_utc_seconds(gps);
  return gps_minus_utc_seconds(gps - first);
}

std::string d19(double v) { return fields("%19.12E", v); }

}  // namespace

double RinexWriter::estimate_bytes(const Scenario& s) {
  if (!s.gps.enabled || !s.output.rinex) return 0.0;
  const auto epochs = static_cast<double>(s.epochs() + 1);
  // An epoch line of 36 bytes and about 10 satellites of 68 bytes, in each observation file.
  return 2.0 * epochs * (36.0 + 10.0 * 68.0);
}

RinexWriter::RinexWriter(const Scenario& scenario, const std::filesystem::path& folder)
    : scenario_(scenario),
      observations_{OutputFile(folder, "base.obs"), OutputFile(folder, "rover.obs")},
      navigation_(folder, "nav.rnx") {}

void RinexWriter::write_headers(const EpochRecord& first) {
  const Scenario& s = scenario_;
  const bool leo = s.gps.platform.kind == PlatformParams::Kind::leo;
  const char* names[2] = {"base", "rover"};
  for (std::size_t a = 0; a < 2; ++a) {
    std::string h;
    h += header(fields("%9.2f%11s%-20s%-20s", 3.04, "", "OBSERVATION DATA", "G: GPS"),
                "RINEX VERSION / TYPE");
    h += program_line(s);
    h += header("gpsatt synthetic data: " + s.name, "COMMENT");
    h += header(a == 0 ? "Antenna 1 of the pair (the base, RTKLIB's second file)"
                       : "Antenna 2 of the pair (the rover, RTKLIB's first file)",
                "COMMENT");
    h += header("No ionosphere or troposphere (they cancel over the baseline)", "COMMENT");
    h += header("LLI bit 0: a new pass, or a slip the model injected (the", "COMMENT");
    h += header("software under test is not given that flag)", "COMMENT");
    h += header(names[a], "MARKER NAME");
    h += header(leo ? "SPACEBORNE" : "NON_GEODETIC", "MARKER TYPE");
    h += header(fields("%-20s%-40s", "gpsatt", "synthetic"), "OBSERVER / AGENCY");
    h += header(fields("%-20s%-20s%-20s", "0", "GPSATT MODEL", GPSATT_VERSION),
                "REC # / TYPE / VERS");
    h += header(fields("%-20s%-20s", a == 0 ? "1" : "2", "GPSATT ANTENNA"), "ANT # / TYPE");
    const Eigen::Vector3d& p = first.gps_truth.antenna_ecef[a];
    h += header(fields("%14.4f%14.4f%14.4f", p.x(), p.y(), p.z()), "APPROX POSITION XYZ");
    h += header(fields("%14.4f%14.4f%14.4f", 0.0, 0.0, 0.0), "ANTENNA: DELTA H/E/N");
    h += header("G    4 C1C L1C D1C S1C", "SYS / # / OBS TYPES");
    h += header("DBHZ", "SIGNAL STRENGTH UNIT");
    // Required since RINEX 3.01: L1C is the reference signal, no shift applied.
    h += header("G L1C  0.00000", "SYS / PHASE SHIFT");
    h += header(fields("%10.3f", s.sample_time_s()), "INTERVAL");
    h += time_line(start_ns(s), "TIME OF FIRST OBS");
    h += time_line(start_ns(s) + s.epochs() * s.sample_time_ns, "TIME OF LAST OBS");
    h += header(fields("%6d", leap_seconds(s)), "LEAP SECONDS");
    h += header("", "END OF HEADER");
    observations_[a].write(h);
  }
  header_written_ = true;
}

void RinexWriter::on_epoch(const EpochRecord& e) {
  if (!e.has_gps) return;
  if (!header_written_) write_headers(e);
  const Calendar c = calendar_of(start_ns(scenario_) + e.t_ns);
  const GpsMeasurements& m = e.measurements.gps;
  const std::string epoch = fields("> %4d %02d %02d %02d %02d%11.7f  0%3d\n", c.year, c.month,
                                   c.day, c.hour, c.minute, c.second, m.count);
  std::array<std::string, 2> text = {epoch, epoch};
  for (int j = 0; j < m.count; ++j) {
    const GpsObservation& o = m.observations[static_cast<std::size_t>(j)];
    const GpsTruthObservation& tr = e.gps_truth.observations[static_cast<std::size_t>(j)];
    const UndifferencedObservation& u = tr.undifferenced;
    const auto p = static_cast<std::size_t>(o.prn);
    const bool new_pass = last_pass_[p] != o.pass;
    last_pass_[p] = o.pass;
    used_prns_.insert(o.prn);
    for (std::size_t a = 0; a < 2; ++a) {
      // SSI 1–9 from C/N0 (RINEX 3.04 5.7): 9 from 54 dB-Hz, 1 below 12.
      const int ssi = std::clamp(static_cast<int>(std::floor(o.cn0_dbhz[a] / 6.0)), 1, 9);
      const bool lli = new_pass || (a == 1 && u.slipped);
      text[a] +=
          fields("G%02d%14.3f %d%14.3f%c%d%14.3f %d%14.3f %d\n", o.prn, u.code_m[a], ssi,
                 u.phase_cycles[a], lli ? '1' : ' ', ssi, u.doppler_hz[a], ssi, o.cn0_dbhz[a], ssi);
    }
  }
  for (std::size_t a = 0; a < 2; ++a) observations_[a].write(text[a]);
}

void RinexWriter::finish() {
  const Scenario& s = scenario_;
  std::string n;
  n += header(fields("%9.2f%11s%-20s%-20s", 3.04, "", "N: GNSS NAV DATA", "G: GPS"),
              "RINEX VERSION / TYPE");
  n += program_line(s);
  n += header("The almanac as broadcast records: no harmonic terms, dn,", "COMMENT");
  n += header("IDOT, af2 or TGD; one every 2 h for each satellite (the same", "COMMENT");
  n += header("orbit, toe advanced) so every epoch is within RTKLIB's 2 h", "COMMENT");
  n += header("of one (MAXDTOE)", "COMMENT");
  n += header(fields("%6d", leap_seconds(s)), "LEAP SECONDS");
  n += header("", "END OF HEADER");
  const std::int64_t first_s = start_ns(s) / kNanosecondsPerSecond;
  const std::int64_t last_s =
      (start_ns(s) + s.epochs() * s.sample_time_ns) / kNanosecondsPerSecond + 1;
  for (const AlmanacEntry& a : s.gps.almanac.satellites) {
    if (used_prns_.count(a.prn) == 0) continue;
    // The grid of toe: the almanac's toa (whole seconds) plus multiples of 2 h, covering the run.
    const std::int64_t toa =
        static_cast<std::int64_t>(a.week) * 604800 + static_cast<std::int64_t>(std::floor(a.toa_s));
    const auto grid = [&](std::int64_t t, bool up) {
      const double k = static_cast<double>(t - toa) / static_cast<double>(kRecordSpacingS);
      return static_cast<std::int64_t>(up ? std::ceil(k) : std::floor(k));
    };
    for (std::int64_t k = grid(first_s, false); k <= grid(last_s, true); ++k) {
      const std::int64_t toe = toa + k * kRecordSpacingS;
      const int week = static_cast<int>(toe / 604800);
      const double toe_s = static_cast<double>(toe % 604800);
      const BroadcastElements b = broadcast_from_almanac(a, week, toe_s);
      const Calendar c = calendar_of(toe * kNanosecondsPerSecond);
      const double iod = static_cast<double>(((k % 256) + 256) % 256);
      n += fields("G%02d %04d %02d %02d %02d %02d %02d", a.prn, c.year, c.month, c.day, c.hour,
                  c.minute, static_cast<int>(c.second)) +
           d19(b.af0_s) + d19(b.af1_s_per_s) + d19(0.0) + "\n";
      n += "    " + d19(iod) + d19(0.0) + d19(0.0) + d19(b.m0_rad) + "\n";
      n += "    " + d19(0.0) + d19(b.eccentricity) + d19(0.0) + d19(b.sqrt_a) + "\n";
      n += "    " + d19(toe_s) + d19(0.0) + d19(b.omega0_rad) + d19(0.0) + "\n";
      n += "    " + d19(b.inclination_rad) + d19(0.0) + d19(b.arg_perigee_rad) +
           d19(b.omega_dot_rad_s) + "\n";
      n += "    " + d19(0.0) + d19(1.0) + d19(static_cast<double>(week)) + d19(0.0) + "\n";
      n += "    " + d19(2.0) + d19(static_cast<double>(a.health)) + d19(0.0) + d19(iod) + "\n";
      n += "    " + d19(toe_s) + d19(4.0) + "\n";
    }
  }
  navigation_.write(n);
  for (OutputFile& f : observations_) f.finish();
  navigation_.finish();
}

void RinexWriter::publish() {
  for (OutputFile& f : observations_) f.publish();
  navigation_.publish();
}

}  // namespace gpsatt
