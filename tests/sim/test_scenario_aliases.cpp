// The scenario's YAML aliases and its --set overrides: every walk of a document stays linear in
// its size (an alias of a map or list is refused where it is written), an error is blamed on
// the --set that caused it or, through an alias, on the key and the anchor's line, and an index
// in a --set's path is a plain number.
#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "scenario_error.hpp"
#include "sim/scenario/dispersion.hpp"
#include "sim/scenario/scenario_loader.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using gpsatt::InputError;
using gpsatt::load_scenario_text;
using gpsatt::test::error_of;

namespace {

const std::string kHead = "name: x\nseed: 1\nduration_s: 10\n";

// As a campaign reads it first: its dispersions found (every node of the document walked).
std::string campaign_error_of(const std::string& yaml,
                              const std::vector<std::string>& overrides = {}) {
  try {
    (void)gpsatt::scenario_dispersions(yaml, "s.yaml", overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

// Nine levels of lists, each of ten aliases of the one before: 10⁹ leaves once expanded, one
// line a level. `prefix` starts each line (the key or list entry that holds the level; a '#'
// in it stands for the level's number).
std::string nested_aliases(const std::string& prefix, const std::string& first) {
  const auto start = [&](int level) {
    std::string p = prefix;
    if (const auto hash = p.find('#'); hash != std::string::npos)
      p.replace(hash, 1, std::to_string(level));
    return p + "&a" + std::to_string(level) + " ";
  };
  std::string text = start(0) + first + "\n";
  for (int level = 1; level < 9; ++level) {
    text += start(level) + "[";
    for (int k = 0; k < 10; ++k) text += (k ? ", *a" : "*a") + std::to_string(level - 1);
    text += "]\n";
  }
  return text;
}

}  // namespace

TEST_CASE("nested aliases of lists or maps are refused where the first alias is written") {
  // Each refused at its first alias, before any walk of the document (once validate, mc and
  // sweep each walked the 10⁹ expanded nodes).
  const std::string sweep =
      kHead + "sweep:\n" +
      nested_aliases("  - keys: spacecraft.inertia_kgm2\n    values: ", "[1, 2, 3, 4, 5]");
  for (const std::string& m : {error_of(sweep), campaign_error_of(sweep)}) {
    CHECK_THAT(m, StartsWith("s.yaml:8:18: error: *a0 is an alias of a list") &&
                      Contains("aliases (*name) of single values only") &&
                      Contains("its anchor is at line 6:13"));
  }
  const std::string disturbances =
      kHead + "disturbances:\n" + nested_aliases("  - ", "{type: constant, torque_nm: 0}");
  CHECK_THAT(error_of(disturbances), StartsWith("s.yaml:6:10: error: *a0 is an alias of a map") &&
                                         Contains("its anchor is at line 5:5"));
  // Inside a distribution's parameters, which no walk enters: refused all the same.
  const std::string parameters = kHead +
                                 "spacecraft:\n  inertia_kgm2: !uniform\n    min: 1\n    max: 2\n" +
                                 nested_aliases("    level#: ", "[1, 2]");
  for (const std::string& m : {error_of(parameters), campaign_error_of(parameters)}) {
    CHECK_THAT(m, StartsWith("s.yaml:9:18: error: *a0 is an alias of a list") &&
                      Contains("anchor is at line 8:13"));
  }
  // An alias inside its own anchor (a cycle: any walk recursed without end).
  CHECK_THAT(error_of(kHead + "spacecraft: &s {inertia_kgm2: *s}\n"),
             StartsWith("s.yaml:4:31: error: *s is an alias of a map"));
  CHECK_THAT(campaign_error_of(kHead + "x: &l [1, *l]\n"),
             StartsWith("s.yaml:4:11: error: *l is an alias of a list"));
  // In a --set's value: named by the --set.
  CHECK(error_of(kHead, {"seed=2", "disturbances=[&d {type: constant, torque_nm: 0}, *d]"}) ==
        "--set 'disturbances=[&d {type: constant, torque_nm: 0}, *d]': error: *d is an alias of a "
        "map: a scenario takes aliases (*name) of single values only; write the map out where it "
        "is used");
}

TEST_CASE("aliases of single values stay valid, nested distributions are refused by their own") {
  const std::string scalars = kHead +
                              "spacecraft: {inertia_kgm2: &i 150, initial_theta_deg: &z 0}\n"
                              "controller: {kp_nm_per_rad: *i, kd_nms_per_rad: *i}\n"
                              "disturbances: [{type: constant, torque_nm: *z}, "
                              "{type: constant, torque_nm: *z}]\n";
  const auto s = load_scenario_text(scalars, "s.yaml").scenario;
  CHECK(s.inertia_kgm2 == 150.0);
  CHECK(s.controller.kd_nms_per_rad == 150.0);
  CHECK(s.disturbances.constants_nm.size() == 2);
  // Distributions nested through aliases: the first level's values are not single values.
  const std::string nested = kHead + "spacecraft:\n  inertia_kgm2: !choice [1]\nsweep:\n" +
                             nested_aliases("  - keys: x\n    values: !choice ", "[1, 2]");
  CHECK_THAT(campaign_error_of(nested), Contains("!choice values must be single values"));
  // One distribution under two keys: the message names both keys.
  CHECK_THAT(campaign_error_of(kHead + "spacecraft: {inertia_kgm2: &j !normal {mean: 2, std: 1}}\n"
                                       "controller: {kd_nms_per_rad: *j}\n"),
             Contains("controller.kd_nms_per_rad: the same distribution node as "
                      "spacecraft.inertia_kgm2"));
}

TEST_CASE("a value through an alias is blamed at the key, with the anchor's line") {
  CHECK(error_of(kHead + "sample_time_s: &t 0.5\nlut:\n  fir: {order: *t}\n") ==
        "s.yaml:6:9: error: lut.fir.order: expected a whole number, got '0.5' (through an alias "
        "of the value at line 4:16)");
  CHECK(error_of("name: &n x\nseed: 1\nduration_s: 10\nspacecraft:\n  inertia_kgm2: *n\n") ==
        "s.yaml:5:3: error: spacecraft.inertia_kgm2: expected a number, got 'x' (through an alias "
        "of the value at line 1:7)");
  // The anchor in the sweep section (which a single run skips), the alias in the scenario.
  CHECK(error_of(kHead + "sweep: [{keys: seed, values: [&neg -5, 1]}]\n"
                         "spacecraft: {inertia_kgm2: *neg}\n") ==
        "s.yaml:5:14: error: spacecraft.inertia_kgm2: must be > 0, got -5 (through an alias of "
        "the value at line 4:31)");
  // An entry of a list, a number in a list of three, a distribution's weight.
  CHECK_THAT(error_of("name: &n x\nseed: 1\nduration_s: 10\ndisturbances: [*n]\n"),
             StartsWith("s.yaml:4:1: error: disturbances[0]: expected a map of keys, got 'x'") &&
                 Contains("(through an alias of the value at line 1:7)"));
  CHECK_THAT(campaign_error_of("name: x\nseed: &s -1\nduration_s: 10\n"
                               "spacecraft: {inertia_kgm2: !choice {values: [1, 2], weights: "
                               "[*s, 1]}}\n"),
             StartsWith("s.yaml:4:") && Contains("each weight must be a finite number >= 0") &&
                 Contains("(through an alias of the value at line 2:7)"));
  // Without an alias, the place is the value's as before.
  CHECK_THAT(error_of(kHead + "spacecraft: {inertia_kgm2: -1}\n"),
             StartsWith("s.yaml:4:28: error:") && !Contains("alias"));
}

TEST_CASE("an error in an override is blamed on that override, not another") {
  // The second of several --set, each way it can go wrong: an unknown key it makes, a value
  // out of range, a key under a single value, a list that is not there.
  CHECK_THAT(error_of(kHead, {"duration_s=60", "nothing.deeper.still=5"}),
             StartsWith("--set 'nothing.deeper.still=5': error: unknown key 'nothing'"));
  CHECK_THAT(error_of(kHead, {"nothing.deeper.still=5"}),
             StartsWith("--set 'nothing.deeper.still=5': error: unknown key 'nothing'"));
  CHECK_THAT(error_of(kHead, {"seed=3", "controller.reference.type=step", "duration_s=20"}),
             StartsWith("--set 'controller.reference.type=step': error: "
                        "controller.reference.final_deg: missing required key"));
  CHECK_THAT(error_of(kHead, {"duration_s=60", "spacecraft.inertia_kgm2=-2", "seed=4"}),
             StartsWith("--set 'spacecraft.inertia_kgm2=-2': error:"));
  CHECK_THAT(error_of(kHead, {"seed=3", "lut.fir.ordre=2"}),
             StartsWith("--set 'lut.fir.ordre=2': error: unknown key 'ordre' in lut.fir"));
  CHECK(error_of(kHead, {"estimators.0.name=a"}) ==
        "--set 'estimators.0.name=a': error: 'estimators' is not given, so it has no entry [0]; "
        "give the whole list (--set 'estimators=[...]')");
  CHECK_THAT(error_of(kHead, {"seed=1", "duration_s.x=1"}),
             StartsWith("--set 'duration_s.x=1': error: 'duration_s' is a single value"));
  // A later --set of a whole section replaces what an earlier one gave inside it.
  CHECK_THAT(error_of(kHead, {"integrator.rtol=1e-9", "integrator={rtoll: 1}"}),
             StartsWith("--set 'integrator={rtoll: 1}': error: unknown key 'rtoll'"));
  CHECK_THAT(error_of(kHead, {"integrator={rtol: 1e-9}", "integrator.atoll=1"}),
             StartsWith("--set 'integrator.atoll=1': error: unknown key 'atoll'"));
  // An error in the file next to a --set stays the file's.
  CHECK_THAT(error_of(kHead + "spacecraft: {inertia: 1}\n", {"spacecraft.inertia_kgm2=3"}),
             StartsWith("s.yaml:4:14: error: unknown key 'inertia'"));
}

TEST_CASE("an index in a --set's path is a plain number within the list") {
  for (const std::string index : {"0abc", "0x0", "+0", "0e0", "-1", "01", "00", " 1", "1 ", ""}) {
    INFO("'" + index + "'");
    const std::string argument = "disturbances." + index + ".amplitude_nm=0.02";
    const std::string m = error_of(kHead, {"seed=2", argument});
    CHECK_THAT(m, StartsWith("--set '" + argument + "': error:"));
    if (!index.empty())
      CHECK_THAT(m, Contains("'disturbances' is a list: expected an index, got '" + index + "'"));
  }
  // "1.0" is two steps: entry 1 (past the end), then a key "0".
  CHECK_THAT(error_of(kHead, {"disturbances.1.0.amplitude_nm=0.02"}),
             Contains("'disturbances' has 1 entries, no [1]"));
  CHECK_THAT(error_of(kHead, {"disturbances.99999999999999999999999.amplitude_nm=1"}),
             Contains("'disturbances' has 1 entries, no [99999999999999999999999]"));
  // The plain ones still reach their entry (no appending past the end, as before).
  const auto s =
      load_scenario_text(kHead + "disturbances: [{type: sinusoid}, {type: sinusoid}]\n", "s.yaml",
                         {"disturbances.0.amplitude_nm=0.02", "disturbances.1.amplitude_nm=0.03"})
          .scenario;
  REQUIRE(s.disturbances.sinusoids.size() == 2);
  CHECK(s.disturbances.sinusoids[0].amplitude_nm == 0.02);
  CHECK(s.disturbances.sinusoids[1].amplitude_nm == 0.03);
  CHECK_THAT(error_of(kHead, {"disturbances.1.amplitude_nm=1"}), Contains("has 1 entries"));
}
