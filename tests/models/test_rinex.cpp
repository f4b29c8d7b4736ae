// RINEX 3 observation and navigation readers, and the broadcast ephemeris, on real files
// (tests/data/real/, tests/data/README.md: their provenance) and on small texts with faults.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "models/data_file.hpp"
#include "models/gps/almanac.hpp"
#include "models/gps/ephemeris.hpp"
#include "models/gps/orbit.hpp"
#include "models/rinex/rinex_obs.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

const std::string kReal = std::string(GPSATT_TEST_DATA) + "/real/static_1m_2024-06-24";

// A header line: the content in columns 1-60, the label after it.
std::string hline(const std::string& content, const std::string& label) {
  char buffer[128];
  std::snprintf(buffer, sizeof buffer, "%-60s%-20s\n", content.c_str(), label.c_str());
  return buffer;
}

// A satellite line: the satellite and its observations (value, LLI, SSI), 16 columns each.
std::string sat(const std::string& id, const std::vector<std::string>& values) {
  std::string line = id;
  for (const std::string& v : values) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%14s%s", v.substr(0, v.find('|')).c_str(),
                  v.find('|') == std::string::npos ? "  " : v.substr(v.find('|') + 1).c_str());
    line += buffer;
  }
  while (!line.empty() && line.back() == ' ') line.pop_back();
  return line + "\n";
}

// A small mixed file: GPS C1C L1C D1C S1C, Galileo C1C L1C; two epochs (lines 7 and 11).
std::string small_header(const std::string& time_system = "GPS") {
  return hline("     3.04           OBSERVATION DATA    M", "RINEX VERSION / TYPE") +
         hline("G    4 C1C L1C D1C S1C", "SYS / # / OBS TYPES") +
         hline("E    2 C1C L1C", "SYS / # / OBS TYPES") + hline("     1.000", "INTERVAL") +
         hline("  2024     6    24     8    20    0.0000000     " + time_system,
               "TIME OF FIRST OBS") +
         hline("", "END OF HEADER");
}
const std::string kEpoch1 = "> 2024 06 24 08 20  0.0000000  0  3\n";
const std::string kG05 = sat("G05", {"20437584.735| 7", "107400233.901|07", "39.609| 7", "47.031"});
const std::string kE04 = sat("E04", {"24494249.114| 7", "128718180.960|07"});
const std::string kG07 = sat("G07", {"25974293.278| 5", "136495814.066|15"});
const std::string kEpoch2 = "> 2024 06 24 08 20  1.0000000  0  1      0.000000123456\n";
const std::string kG05b = sat("G05", {"20437584.935| 7", "107400234.901|07"});
std::string small_obs() { return small_header() + kEpoch1 + kG05 + kE04 + kG07 + kEpoch2 + kG05b; }

std::string obs_error(const std::string& text, const gpsatt::RinexCodes& codes = {}) {
  try {
    (void)gpsatt::parse_rinex_obs(text, "small.obs", codes);
  } catch (const gpsatt::DataFileError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string nav_error(const std::string& text) {
  try {
    (void)gpsatt::parse_rinex_nav(text, "small.nav");
  } catch (const gpsatt::DataFileError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("the real RINEX 3.04 observation file reads as its header and 301 epochs") {
  const auto obs = gpsatt::read_rinex_obs(kReal + "/base.obs", {});
  const auto& h = obs.header;
  CHECK(h.version == 3.04);
  CHECK(h.marker_name == "SEPT");
  CHECK(h.receiver_type == "SEPT MOSAIC-X5");
  CHECK(h.approx_position_ecef_m.x() == -3817680.7270);
  CHECK(h.approx_position_ecef_m.y() == 3562839.5216);
  CHECK(h.approx_position_ecef_m.z() == 3650159.2407);
  CHECK(h.antenna_delta_hen_m.isZero());
  CHECK(h.interval_s == 1.0);
  CHECK(h.snr_unit == "DBHZ");
  CHECK(h.time_system == "GPS");
  CHECK(h.header_lines == 42);
  // The header's G "SYS / # / OBS TYPES", 17 types over two lines.
  CHECK(h.gps_types == std::vector<std::string>{"X1", "C1C", "L1C", "D1C", "S1C", "C2W", "L2W",
                                                "D2W", "S2W", "C2L", "L2L", "D2L", "S2L", "C5Q",
                                                "L5Q", "D5Q", "S5Q"});
  REQUIRE(obs.epochs.size() == 301);
  const auto& first = obs.epochs.front();
  CHECK(first.week == 2320);
  CHECK(first.tow_s == 116400.0);
  CHECK(first.line == 43);
  CHECK(first.flag == 0);
  CHECK(std::isnan(first.clock_offset_s));
  // The GPS satellites of the first epoch, as the file lists them (57 satellites in all).
  std::vector<int> prns;
  for (const auto& s : first.gps) prns.push_back(s.prn);
  CHECK(prns == std::vector<int>{5, 7, 11, 13, 14, 15, 18, 20, 22, 24, 29, 30});
  // G05 at the first epoch, copied from the file's text:
  // "G05         5.000    20437584.735 7 107400233.90107        39.609 7        47.031 ..."
  const auto& g05 = first.gps.front();
  CHECK(g05.pseudorange_m == 20437584.735);
  CHECK(g05.phase_cycles == 107400233.901);
  CHECK(g05.phase_lli == 0);
  CHECK(g05.doppler_hz == 39.609);
  CHECK(g05.snr_dbhz == 47.031);
  for (std::size_t k = 1; k < obs.epochs.size(); ++k) {
    CHECK(obs.epochs[k].week == 2320);
    CHECK(obs.epochs[k].tow_s == 116400.0 + static_cast<double>(k));
  }
  CHECK(obs.epochs.back().tow_s == 116700.0);

  const auto rover = gpsatt::read_rinex_obs(kReal + "/rover.obs", {});
  CHECK(rover.epochs.size() == 301);
  CHECK(rover.epochs.front().tow_s == 116400.0);
}

TEST_CASE("other GPS codes are read by name, an absent SNR or Doppler code gives NaN") {
  gpsatt::RinexCodes codes;
  codes.pseudorange = "C2W";
  codes.phase = "L2W";
  codes.snr = "S9X";  // not in the file
  codes.doppler = "";
  const auto obs = gpsatt::read_rinex_obs(kReal + "/base.obs", codes);
  const auto& g05 = obs.epochs.front().gps.front();
  // "... 20437579.112 8  83688469.71508 ..." (C2W, then L2W with LLI 0, SSI 8)
  CHECK(g05.pseudorange_m == 20437579.112);
  CHECK(g05.phase_cycles == 83688469.715);
  CHECK(std::isnan(g05.snr_dbhz));
  CHECK(std::isnan(g05.doppler_hz));
}

TEST_CASE("a small mixed observation text: GPS kept, Galileo skipped, flags and clock read") {
  const auto obs = gpsatt::parse_rinex_obs(small_obs(), "small.obs", {});
  REQUIRE(obs.epochs.size() == 2);
  REQUIRE(obs.epochs[0].gps.size() == 2);
  CHECK(obs.epochs[0].gps[1].prn == 7);
  CHECK(obs.epochs[0].gps[1].phase_lli == 1);
  CHECK(std::isnan(obs.epochs[0].gps[1].doppler_hz));  // the line ends after L1C
  CHECK(obs.epochs[1].line == 11);
  CHECK(obs.epochs[1].tow_s == 116401.0);
  CHECK(obs.epochs[1].clock_offset_s == 0.000000123456);
  // An event (flag 4, two header lines) and a power failure (flag 1) in between.
  const std::string text = small_header() + kEpoch1 + kG05 + kE04 + kG07 +
                           ">                              4  2\n" + hline("a comment", "COMMENT") +
                           hline("", "END OF HEADER") + "> 2024 06 24 08 20  1.0000000  1  1\n" +
                           kG05b;
  const auto events = gpsatt::parse_rinex_obs(text, "small.obs", {});
  REQUIRE(events.epochs.size() == 2);
  CHECK(events.epochs[1].flag == 1);
  CHECK(events.epochs[1].line == 14);
  CHECK(events.epochs[1].gps.front().pseudorange_m == 20437584.935);
}

TEST_CASE("faulty observation files are refused with the file, the line and the fault") {
  CHECK_THAT(
      obs_error(hline("     2.11           OBSERVATION DATA    G (GPS)", "RINEX VERSION / TYPE") +
                hline("", "END OF HEADER")),
      StartsWith("small.obs:1: error: RINEX 2.11 observation file: gpsatt reads RINEX 3 "
                 "(convert it, e.g. with gfzrnx or RTKLIB's convbin)"));
  gpsatt::RinexCodes l2;
  l2.phase = "L2C";
  CHECK_THAT(obs_error(small_obs(), l2),
             StartsWith("small.obs:2: error: the GPS observation types (C1C L1C D1C S1C) have no "
                        "L2C (the carrier phase code); choose another code by key"));
  // The epoch of line 7 lists 3 satellites; the file ends after 1, or a new epoch starts.
  CHECK_THAT(obs_error(small_header() + kEpoch1 + kG05),
             StartsWith("small.obs:8: error: the file ends inside the epoch of line 7"));
  CHECK_THAT(
      obs_error(small_header() + kEpoch1 + kG05 + kEpoch2 + kG05b),
      StartsWith("small.obs:9: error: a new epoch record, but the epoch of line 7 listed 3"));
  CHECK_THAT(obs_error(small_header() + "hello world\n"),
             StartsWith("small.obs:7: error: expected an epoch record starting with '>', got "
                        "'hello world'"));
  CHECK_THAT(obs_error(small_header() + kEpoch1 + kG05 + kE04 + kG07 + kEpoch1 + kG05b),
             StartsWith("small.obs:11: error: epoch time week 2320 116400.0000000 s is not after "
                        "the previous epoch's (line 7)"));
  CHECK_THAT(obs_error(small_header() + kEpoch1 + kG05.substr(0, 30) + "\n" + kE04 + kG07),
             StartsWith("small.obs:8: error: satellite G05: the line ends inside an "
                        "observation's value (cut short?)"));
  CHECK_THAT(obs_error(small_header() + kEpoch1 + sat("G05", {"2043x584.735"}) + kE04 + kG07),
             StartsWith("small.obs:8: error: G05 C1C: expected a number, got '2043x584.735'"));
  CHECK_THAT(obs_error(small_header() + kEpoch1 + sat("G05", {"nan"}) + kE04 + kG07),
             StartsWith("small.obs:8: error: G05 C1C: expected a number, got 'nan'"));
  CHECK_THAT(obs_error(small_header("GLO") + kEpoch1 + kG05 + kE04 + kG07),
             StartsWith("small.obs:5: error: time system 'GLO' (TIME OF FIRST OBS)"));
  CHECK_THAT(obs_error(small_header().substr(0, 81 * 5)),
             StartsWith("small.obs:5: error: the header has no END OF HEADER line"));
  CHECK_THAT(obs_error(small_header() + kEpoch1 + kG05 + sat("R01", {"1"}) + kG07),
             StartsWith("small.obs:9: error: satellite R01: system R has no observation types"));
  CHECK_THAT(obs_error("garbage\n"),
             StartsWith("small.obs:1: error: not a RINEX observation file"));
  CHECK_THAT(obs_error(""), StartsWith("small.obs:1: error:"));
}

namespace {

const std::string kNavHeader =
    hline("     3.04           N: GNSS NAV DATA    M: MIXED", "RINEX VERSION / TYPE") +
    hline("    18", "LEAP SECONDS") + hline("", "END OF HEADER");
// G05's record and R01's, copied from base.nav (lines 11-18 and 115-118).
const std::string kNavG05 =
    "G05 2024 06 24 10 00 00-1.774230040610E-04-1.364242052659E-12 0.000000000000E+00\n"
    "     7.200000000000E+01-9.821875000000E+01 4.293035965037E-09 1.714815412488E+00\n"
    "    -5.291774868965E-06 5.927642923780E-03 1.830980181694E-06 5.153635631561E+03\n"
    "     1.224000000000E+05 3.352761268616E-08 2.520897825810E+00-5.774199962616E-08\n"
    "     9.719266524177E-01 3.536250000000E+02 1.273307347665E+00-8.275344701323E-09\n"
    "    -2.610823036973E-10 1.000000000000E+00 2.320000000000E+03 0.000000000000E+00\n"
    "     2.000000000000E+00 0.000000000000E+00-1.071020960808E-08 7.200000000000E+01\n"
    "     1.152180000000E+05 4.000000000000E+00\n";
const std::string kNavR01 =
    "R01 2024 06 24 08 15 00 8.934084326029E-05 9.094947017729E-13 1.152000000000E+05\n"
    "    -1.373688769531E+04-1.554378509521E+00 9.313225746155E-10 0.000000000000E+00\n"
    "    -3.309238281250E+03-2.458472251892E+00 1.862645149231E-09 1.000000000000E+00\n"
    "     2.124241259766E+04-1.386628150940E+00-1.862645149231E-09 0.000000000000E+00\n";

}  // namespace

TEST_CASE("the real RINEX 3.04 navigation file reads as its GPS records") {
  const auto nav = gpsatt::read_rinex_nav(kReal + "/base.nav");
  REQUIRE(nav.gps.size() == 13);  // grep -c '^G[0-9][0-9] ' base.nav
  const auto& g05 = nav.gps.front();
  // Line 11 of base.nav and the 7 after it.
  CHECK(g05.prn == 5);
  CHECK(g05.line == 11);
  CHECK(g05.week == 2320);
  CHECK(g05.toc_s == 122400.0);  // Monday 10:00:00
  CHECK(g05.toe_s == 122400.0);
  CHECK(g05.af0 == -1.774230040610E-04);
  CHECK(g05.af1 == -1.364242052659E-12);
  CHECK(g05.iode == 72);
  CHECK(g05.crs == -9.821875000000E+01);
  CHECK(g05.delta_n == 4.293035965037E-09);
  CHECK(g05.m0 == 1.714815412488E+00);
  CHECK(g05.e == 5.927642923780E-03);
  CHECK(g05.sqrt_a == 5.153635631561E+03);
  CHECK(g05.omega0 == 2.520897825810E+00);
  CHECK(g05.i0 == 9.719266524177E-01);
  CHECK(g05.omega_dot == -8.275344701323E-09);
  CHECK(g05.idot == -2.610823036973E-10);
  CHECK(g05.health == 0);
  CHECK(g05.tgd == -1.071020960808E-08);
  // G15's toc (09:59:44) is not its toe.
  const auto* g15 = gpsatt::select_ephemeris(nav, 15, 2320, 116400.0);
  REQUIRE(g15 != nullptr);
  CHECK(g15->toc_s == 122384.0);
  CHECK(gpsatt::select_ephemeris(nav, 5, 2320, 116400.0) == &g05);
  CHECK(gpsatt::select_ephemeris(nav, 5, 2320, 122400.0 + 14401.0) == nullptr);
  CHECK(gpsatt::select_ephemeris(nav, 5, 2321, 122400.0) == nullptr);
  CHECK(gpsatt::select_ephemeris(nav, 1, 2320, 116400.0) == nullptr);  // no G01 record
}

TEST_CASE("the broadcast position and clock agree with an independent evaluation to 1 mm") {
  const auto nav = gpsatt::parse_rinex_nav(kNavHeader + kNavG05, "small.nav");
  REQUIRE(nav.gps.size() == 1);
  const auto& g05 = nav.gps.front();
  // Printed by tests/reference/broadcast_orbit.py (IS-GPS-200 by hand, in plain Python).
  const Eigen::Vector3d at_116400(-17114566.8283, 7770286.4529, 18617095.4915);
  const Eigen::Vector3d at_124200(-26041372.5870, 4870942.9739, -2631024.0777);
  CHECK((gpsatt::broadcast_position_ecef(g05, 2320, 116400.0) - at_116400).norm() < 1e-3);
  CHECK((gpsatt::broadcast_position_ecef(g05, 2320, 124200.0) - at_124200).norm() < 1e-3);
  CHECK(gpsatt::broadcast_clock_offset_s(g05, 2320, 116400.0) ==
        Approx(-1.774249619706004e-04).margin(1e-15));
  CHECK(gpsatt::broadcast_clock_offset_s(g05, 2320, 124200.0) ==
        Approx(-1.774378962776937e-04).margin(1e-15));
  // The same time written in the week before: t − toe across weeks.
  CHECK((gpsatt::broadcast_position_ecef(g05, 2319, 124200.0 + 604800.0) - at_124200).norm() <
        1e-3);
}

TEST_CASE("the real pseudoranges less the broadcast ranges share one receiver clock offset") {
  // At the first epoch, for each GPS satellite: ρ − |r_sat(t − ρ/c − dt_sat) − r_antenna|
  // + c dt_sat is the receiver's clock offset (c dt_r) plus the atmosphere and the Earth's
  // rotation during the signal's flight (left out, tens of metres): one value within 100 m.
  constexpr double c = 299792458.0;
  const auto nav = gpsatt::read_rinex_nav(kReal + "/base.nav");
  const auto obs = gpsatt::read_rinex_obs(kReal + "/base.obs", {});
  const auto& epoch = obs.epochs.front();
  std::vector<double> offsets;
  for (const auto& s : epoch.gps) {
    const auto* eph = gpsatt::select_ephemeris(nav, s.prn, epoch.week, epoch.tow_s);
    REQUIRE(eph != nullptr);
    const double sent = epoch.tow_s - s.pseudorange_m / c;
    const double clock = gpsatt::broadcast_clock_offset_s(*eph, epoch.week, sent);
    const Eigen::Vector3d r = gpsatt::broadcast_position_ecef(*eph, epoch.week, sent - clock);
    offsets.push_back(s.pseudorange_m - (r - obs.header.approx_position_ecef_m).norm() + c * clock);
  }
  REQUIRE(offsets.size() == 12);
  const auto [low, high] = std::minmax_element(offsets.begin(), offsets.end());
  INFO("receiver clock offset about " << *low << " m");
  CHECK(*high - *low < 100.0);
  CHECK(std::abs(*low) < 3e5);  // within 1 ms
}

TEST_CASE("an almanac written as a broadcast record flies the almanac's orbit") {
  auto almanac = gpsatt::read_yuma_almanac(std::string(GPSATT_TEST_DATA) + "/yuma_2020-01-01.alm");
  gpsatt::resolve_almanac_weeks(almanac, 2086);
  double worst = 0.0;
  for (const auto& entry : almanac.satellites) {
    const gpsatt::BroadcastEphemeris eph = gpsatt::ephemeris_from_almanac(entry);
    CHECK(eph.toe_s == entry.toa_s);
    gpsatt::GpsSatelliteOrbit orbit(entry, 2086, 500000.0);
    // Across the end of week 2086 (604800 s) and a day on.
    for (const double t : {0.0, 1.0, 60.0, 3600.0, 20000.0, 104799.0, 104801.0, 190000.0}) {
      double tow = 500000.0 + t;
      int week = 2086;
      if (tow >= 604800.0) {
        tow -= 604800.0;
        ++week;
      }
      worst = std::max(
          worst, (gpsatt::broadcast_position_ecef(eph, week, tow) - orbit.position_ecef(t)).norm());
    }
  }
  INFO("worst difference " << worst << " m");
  CHECK(worst < 1e-3);
}

TEST_CASE("a navigation text: D exponents, skipped systems, and faults with file and line") {
  std::string d_exponents = kNavG05;
  for (char& c : d_exponents)
    if (c == 'E') c = 'D';
  const auto nav = gpsatt::parse_rinex_nav(kNavHeader + kNavR01 + d_exponents, "small.nav");
  REQUIRE(nav.gps.size() == 1);
  CHECK(nav.gps.front().line == 8);
  CHECK(nav.gps.front().sqrt_a == 5153.635631561);
  CHECK(nav.gps.front().toe_s == 122400.0);

  CHECK_THAT(nav_error(kNavHeader + kNavR01),
             StartsWith("small.nav:7: error: the file has no GPS navigation records"));
  CHECK_THAT(nav_error(hline("     2.10           N: GPS NAV DATA", "RINEX VERSION / TYPE") +
                       hline("", "END OF HEADER")),
             StartsWith("small.nav:1: error: RINEX 2.10 navigation file: gpsatt reads RINEX 3"));
  CHECK_THAT(
      nav_error(hline("     3.04           N: GNSS NAV DATA    M: MIXED", "RINEX VERSION / TYPE") +
                kNavG05),
      StartsWith("small.nav:9: error: the header has no END OF HEADER line"));
  CHECK_THAT(nav_error(kNavHeader + kNavG05.substr(0, 81 * 5)),
             StartsWith("small.nav:8: error: the file ends inside the record of G05 (line 4)"));
  CHECK_THAT(nav_error(kNavHeader + kNavG05.substr(0, 81 * 5) + kNavR01),
             StartsWith("small.nav:9: error: the record of G05 (line 4) has 4 of its 7"));
  std::string garbled = kNavG05;
  garbled.replace(81 * 2 + 4 + 19 + 3, 3, "x.y");  // inside e
  CHECK_THAT(nav_error(kNavHeader + garbled),
             StartsWith("small.nav:6: error: G05 e: expected a number"));
  CHECK_THAT(nav_error(kNavHeader + "hello\n"),
             StartsWith("small.nav:4: error: expected a navigation record"));
}
