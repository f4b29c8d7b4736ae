// libFuzzer targets for every reader of user input. One program, the target chosen by the
// FUZZ_FUNCTION compile definition (scenario, almanac, recorded, lut, journal, set, rinex_obs,
// rinex_nav). Each reader
// must either accept its input or throw its documented error (InputError, DataFileError);
// anything else (a crash, a sanitizer report, another exception escaping, a hang) is a finding.
//
// scenario: the input is a scenario's YAML; lines "#set KEY=VALUE" in it are also passed as
//   --set overrides, and its dispersions are read and drawn as a campaign does.
// almanac: YUMA and SEM parsers on the same text.
// recorded: the recorded error-stream reader.
// lut: the look-up-table reader.
// journal: the input as a campaign's runs.jsonl in a folder of its own: the journal indexed and
//   checked as --resume does (its cut last line cut off), every run's line read back, and the
//   final files written from it; the repaired journal then reads back to the same runs.
// set: --set arguments (the input's lines) on a small valid scenario.
// rinex_obs: the RINEX 3 observation reader, with the default codes and with L2 codes.
// rinex_nav: the RINEX 3 navigation reader; each record's position and clock evaluated, and
//   the ephemeris selected at its toe.
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "models/gps/almanac.hpp"
#include "models/gps/ephemeris.hpp"
#include "models/multipath.hpp"
#include "models/rinex/rinex_obs.hpp"
#include "sim/campaign/final_files.hpp"
#include "sim/campaign/journal.hpp"
#include "sim/io/lut_file.hpp"
#include "sim/scenario/dispersion.hpp"
#include "sim/scenario/scenario_loader.hpp"
#include "tests/temp_dir.hpp"

namespace {

[[maybe_unused]] void fuzz_scenario(const std::string& text) {
  std::vector<std::string> overrides;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("#set ", 0) == 0) overrides.push_back(line.substr(5));
  try {
    gpsatt::ScenarioDocument doc = gpsatt::parse_scenario_document(text, "<fuzz>", overrides);
    const auto dispersions = gpsatt::find_dispersions(doc.document, doc.sources);
    std::vector<std::string> values;
    for (const auto& d : dispersions) {
      values.push_back(d.draw(1, 0));
      (void)d.nominal();
      (void)d.describe();
    }
    gpsatt::substitute_dispersions(doc.document, values);
    const gpsatt::LoadedScenario loaded = gpsatt::read_scenario_document(doc);
    (void)gpsatt::resolved_scenario_text(loaded.resolved);
  } catch (const gpsatt::InputError&) {
  } catch (const gpsatt::DataFileError&) {
  }
}

[[maybe_unused]] void fuzz_almanac(const std::string& text) {
  try {
    (void)gpsatt::parse_yuma_almanac(text, "<fuzz>");
  } catch (const gpsatt::DataFileError&) {
  }
  try {
    (void)gpsatt::parse_sem_almanac(text, "<fuzz>");
  } catch (const gpsatt::DataFileError&) {
  }
}

[[maybe_unused]] void fuzz_recorded(const std::string& text) {
  try {
    const auto s = gpsatt::parse_recorded_stream(text, "<fuzz>", 1.0, true);
    (void)s.at(0.0);
    (void)s.at(1e6);
  } catch (const gpsatt::DataFileError&) {
  }
}

[[maybe_unused]] void fuzz_lut(const std::string& text) {
  try {
    (void)gpsatt::parse_table(text, "<fuzz>");
  } catch (const gpsatt::InputError&) {
  }
}

[[maybe_unused]] void fuzz_journal(const std::string& text) {
  const gpsatt::test::TempDir dir("gpsatt-fuzz-journal");
  std::ofstream(dir / "runs.jsonl", std::ios::binary) << text;
  gpsatt::campaign::Definition d;  // 8 runs, master seed 7, one dispersed key
  d.name = "fuzz";
  d.seed = 7;
  d.runs = 8;
  gpsatt::Dispersion inertia;
  inertia.path = "spacecraft.inertia_kgm2";
  inertia.mean = 200.0;
  inertia.std = 10.0;
  d.dispersions.push_back(inertia);
  try {
    const gpsatt::campaign::Journal journal(dir.path(), "runs.jsonl", d);
    for (const std::int64_t i : journal.runs()) (void)journal.line(i);
    (void)gpsatt::campaign::write_final_files(d, journal, dir.path());
    const gpsatt::campaign::Journal repaired(dir.path(), "", d);
    if (repaired.runs() != journal.runs()) __builtin_trap();
  } catch (const gpsatt::InputError&) {
  }
}

// set: the input's lines, each a --set argument (KEY=VALUE), applied to a small valid
// scenario with lists, sections and a distribution, then loaded as fuzz_scenario loads.
[[maybe_unused]] void fuzz_set(const std::string& text) {
  static constexpr const char* kScenario =
      "name: fuzz\nseed: 1\nduration_s: 10\n"
      "spacecraft: {inertia_kgm2: &i 200, initial_theta_deg: 0.5}\n"
      "controller: {reference: {type: step, final_deg: 1, time_s: 5}, kd_nms_per_rad: *i}\n"
      "disturbances: [{type: sinusoid}, {type: constant, torque_nm: 0.001}]\n"
      "raw_attitude: {source: statistical}\n"
      "estimators: [{name: k, type: simple_kinematic}]\n"
      "integrator: {rtol: !uniform {min: 1e-10, max: 1e-9}}\n"
      "sweep: [{keys: spacecraft.inertia_kgm2, values: [190, 210]}]\n";
  std::vector<std::string> overrides;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line) && overrides.size() < 64;)
    overrides.push_back(line);
  try {
    gpsatt::ScenarioDocument doc = gpsatt::parse_scenario_document(kScenario, "<fuzz>", overrides);
    const auto dispersions = gpsatt::find_dispersions(doc.document, doc.sources);
    std::vector<std::string> values;
    for (const auto& d : dispersions) values.push_back(d.draw(1, 0));
    gpsatt::substitute_dispersions(doc.document, values);
    const gpsatt::LoadedScenario loaded = gpsatt::read_scenario_document(doc);
    (void)gpsatt::resolved_scenario_text(loaded.resolved);
  } catch (const gpsatt::InputError&) {
  } catch (const gpsatt::DataFileError&) {
  }
}

[[maybe_unused]] void fuzz_rinex_obs(const std::string& text) {
  try {
    (void)gpsatt::parse_rinex_obs(text, "<fuzz>", {});
  } catch (const gpsatt::DataFileError&) {
  }
  gpsatt::RinexCodes l2;
  l2.pseudorange = "C2W";
  l2.phase = "L2W";
  l2.snr = "S2W";
  l2.doppler = "D2W";
  try {
    (void)gpsatt::parse_rinex_obs(text, "<fuzz>", l2);
  } catch (const gpsatt::DataFileError&) {
  }
}

[[maybe_unused]] void fuzz_rinex_nav(const std::string& text) {
  try {
    const gpsatt::RinexNavigation nav = gpsatt::parse_rinex_nav(text, "<fuzz>");
    for (const gpsatt::BroadcastEphemeris& eph : nav.gps) {
      (void)gpsatt::broadcast_position_ecef(eph, eph.week, eph.toe_s + 100.0);
      (void)gpsatt::broadcast_clock_offset_s(eph, eph.week, eph.toe_s + 100.0);
      if (gpsatt::select_ephemeris(nav, eph.prn, eph.week, eph.toe_s) == nullptr && eph.health == 0)
        __builtin_trap();
    }
  } catch (const gpsatt::DataFileError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  FUZZ_FUNCTION(text);
  return 0;
}
