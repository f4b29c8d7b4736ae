// The scenario language: defaults, units, overrides, the resolved form, and every class of
// bad input with its location.
#include <catch2/catch.hpp>
#include <numbers>
#include <string>

#include "scenario_error.hpp"
#include "sim/scenario/scenario_loader.hpp"

using Catch::Matchers::Contains;
using gpsatt::InputError;
using gpsatt::load_scenario_text;
using gpsatt::test::error_of;

TEST_CASE("defaults are the paper's") {
  const auto s = load_scenario_text("name: x\nseed: 1\nduration_s: 10\n", "s.yaml").scenario;
  CHECK(s.inertia_kgm2 == 200.0);
  CHECK(s.sample_time_ns == 1'000'000'000);
  CHECK(s.controller.kp_nm_per_rad == 10.0);
  CHECK(s.controller.kd_nms_per_rad == 226.0);
  CHECK(s.feedback.sensor.noise_std_rad == Approx(0.1 * std::numbers::pi / 180).epsilon(1e-15));
  REQUIRE(s.disturbances.sinusoids.size() == 1);
  CHECK(s.disturbances.sinusoids[0].amplitude_nm == 0.01);
  CHECK(s.disturbances.sinusoids[0].angular_frequency_rad_s ==
        Approx(2 * std::numbers::pi * 0.05).epsilon(1e-15));
  CHECK(s.integrator.method == gpsatt::IntegratorConfig::Method::adams);
  CHECK(s.integrator.rtol == 1e-10);
  CHECK(s.epochs() == 10);
}

TEST_CASE("units are converted at the edge: degrees in the file, radians inside") {
  const auto s =
      load_scenario_text("name: x\nseed: 1\nduration_s: 10\nspacecraft: {initial_theta_deg: 90}\n",
                         "s.yaml")
          .scenario;
  CHECK(s.initial_state.theta_rad == Approx(std::numbers::pi / 2).epsilon(1e-15));
}

TEST_CASE("overrides (--set) reach any key, lists included, and the resolved form records them") {
  const auto loaded =
      load_scenario_text("name: x\nseed: 1\nduration_s: 10\n", "s.yaml",
                         {"spacecraft.inertia_kgm2=180", "disturbances.0.amplitude_nm=0.02",
                          "controller.reference={type: step, final_deg: 2, time_s: 5}"});
  CHECK(loaded.scenario.inertia_kgm2 == 180.0);
  CHECK(loaded.scenario.disturbances.sinusoids[0].amplitude_nm == 0.02);
  CHECK(loaded.scenario.reference.kind == gpsatt::ReferenceParams::Kind::step);
  CHECK(loaded.resolved["spacecraft"]["inertia_kgm2"].as<double>() == 180.0);
}

TEST_CASE("the resolved scenario reads back to itself, defaults and seed included") {
  const auto first = load_scenario_text("name: x\nduration_s: 10\n", "s.yaml");
  const std::string text = gpsatt::resolved_scenario_text(first.resolved);
  const auto second = load_scenario_text(text, "resolved.yaml");
  CHECK(gpsatt::resolved_scenario_text(second.resolved) == text);
  CHECK(second.scenario.seed == first.scenario.seed);  // a missing seed is drawn, then recorded
  CHECK(text.find("seed: ") != std::string::npos);
  CHECK(text.find("inertia_kgm2: 200") != std::string::npos);
  CHECK(text.find("type: sinusoid") != std::string::npos);
}

TEST_CASE("doubles survive the resolved form bit for bit") {
  const auto loaded = load_scenario_text("name: x\nseed: 1\nduration_s: 10\n", "s.yaml",
                                         {"spacecraft.inertia_kgm2=200.10000000000002"});
  const auto again = load_scenario_text(gpsatt::resolved_scenario_text(loaded.resolved), "r");
  CHECK(again.scenario.inertia_kgm2 == loaded.scenario.inertia_kgm2);
  CHECK(loaded.scenario.inertia_kgm2 != 200.1);
}

TEST_CASE("bad input: each class names the file, line, column and key") {
  SECTION("unknown key, with the nearest valid key") {
    const auto m = error_of("name: x\nduration_s: 10\nspacecraft:\n  inertia_kg: 200\n");
    CHECK_THAT(m, Contains("s.yaml:4:3:") && Contains("unknown key 'inertia_kg'") &&
                      Contains("did you mean 'inertia_kgm2'"));
  }
  SECTION("unknown top-level key") {
    CHECK_THAT(error_of("name: x\nduration_s: 10\nsample_tme_s: 1\n"),
               Contains("s.yaml:3:1:") && Contains("did you mean 'sample_time_s'"));
  }
  SECTION("wrong type") {
    CHECK_THAT(error_of("name: x\nduration_s: ten\n"),
               Contains("s.yaml:2:13:") && Contains("duration_s") && Contains("expected a number"));
    CHECK_THAT(error_of("name: x\nduration_s: 10\nspacecraft: 3\n"),
               Contains("s.yaml:3:13:") && Contains("spacecraft") && Contains("map"));
  }
  SECTION("out of range") {
    CHECK_THAT(error_of("name: x\nduration_s: 10\nspacecraft: {inertia_kgm2: -200}\n"),
               Contains("s.yaml:3:28:") && Contains("spacecraft.inertia_kgm2") && Contains("> 0"));
    CHECK_THAT(error_of("name: x\nduration_s: 10\nsample_time_s: 0\n"),
               Contains("s.yaml:3:16:") && Contains("sample_time_s") && Contains("> 0"));
    CHECK_THAT(error_of("name: x\nduration_s: 10\nintegrator: {rtol: 2}\n"),
               Contains("s.yaml:3:20:") && Contains("integrator.rtol") && Contains("(0, 1)"));
    CHECK_THAT(error_of("name: x\nduration_s: 10.5\n"),
               Contains("s.yaml:2:13:") && Contains("whole number of samples"));
    CHECK_THAT(error_of("name: x\nduration_s: .nan\n"), Contains("finite"));
  }
  SECTION("value not among the choices") {
    CHECK_THAT(error_of("name: x\nduration_s: 10\nintegrator: {method: euler}\n"),
               Contains("s.yaml:3:22:") && Contains("integrator.method") && Contains("adams"));
  }
  SECTION("missing required key") {
    CHECK_THAT(error_of("name: x\n"),
               Contains("s.yaml:1:1:") && Contains("missing required key 'duration_s'"));
    CHECK_THAT(error_of("name: x\nduration_s: 10\ncontroller: {reference: {type: step}}\n"),
               Contains("controller.reference.final_deg") && Contains("missing"));
  }
  SECTION("duplicate key") {
    CHECK_THAT(
        error_of("name: x\nduration_s: 10\nspacecraft: {inertia_kgm2: 1, inertia_kgm2: 3}\n"),
        Contains("s.yaml:3:31:") && Contains("given twice") && Contains("first at line 3"));
    CHECK_THAT(error_of("name: x\nduration_s: 10\nname: y\n"),
               Contains("s.yaml:3:1:") && Contains("'name' given twice"));
  }
  SECTION("a name that is not a plain file name") {
    for (const char* name : {"..", "a/b", "/tmp/x", "x y"}) {
      CHECK_THAT(error_of(std::string("name: '") + name + "'\nduration_s: 10\n"),
                 Contains("s.yaml:1:7:") && Contains("plain name"));
    }
  }
  SECTION("quoted numbers, huge numbers, skip beyond the end") {
    CHECK_THAT(error_of("name: x\nduration_s: '10'\n"), Contains("quoted"));
    CHECK_THAT(error_of("name: x\nduration_s: 1e400\n"), Contains("out of the range"));
    CHECK_THAT(error_of("name: x\nduration_s: 10\nmetrics: {skip_initial_s: 10}\n"),
               Contains("metrics.skip_initial_s") && Contains("[0, 10)"));
  }
  SECTION("empty file, second document") {
    CHECK_THAT(error_of(""), Contains("s.yaml:1:1:") && Contains("empty"));
    CHECK_THAT(error_of("name: x\nduration_s: 10\n---\nname: y\n"),
               Contains("s.yaml:3:1:") && Contains("second"));
  }
  SECTION("YAML syntax") {
    CHECK_THAT(error_of("name: x\nduration_s: [10\n"), Contains("s.yaml:") && Contains("syntax"));
  }
  SECTION("--set is validated the same way and names itself") {
    CHECK_THAT(error_of("name: x\nduration_s: 10\n", {"spacecraft.inertia_kgm2=-1"}),
               Contains("--set 'spacecraft.inertia_kgm2=-1'") && Contains("> 0"));
    CHECK_THAT(error_of("name: x\nduration_s: 10\n", {"spacecraft.inertia=1"}),
               Contains("unknown key 'inertia'") && Contains("did you mean 'inertia_kgm2'"));
    CHECK_THAT(error_of("name: x\nduration_s: 10\n", {"disturbances.3.amplitude_nm=1"}),
               Contains("has 1 entries"));
    CHECK_THAT(error_of("name: x\nduration_s: 10\n", {"duration_s"}),
               Contains("path.to.key=value"));
  }
}

TEST_CASE("a missing scenario file is reported with its name") {
  try {
    gpsatt::load_scenario_file("/nonexistent/scenario.yaml");
    FAIL("expected an error");
  } catch (const InputError& e) {
    CHECK_THAT(std::string(e.what()),
               Contains("/nonexistent/scenario.yaml") && Contains("cannot open"));
  }
}

TEST_CASE("a control character is refused with its place, before the YAML parser sees it") {
  // The first input fuzz_scenario hung on (NULs next to a stray ','; yaml-cpp 0.7 loops on
  // the ','): tests/fuzz/regressions/scenario/yaml_cpp_hang_on_nul.yaml.
  const std::string hang("# The p\x01\0\0\0's\n  ,\0\0\0\0g: 0.09}\n}\n", 32);
  try {
    (void)gpsatt::load_scenario_text(hang, "h.yaml");
    FAIL("a control character was accepted");
  } catch (const gpsatt::InputError& e) {
    CHECK_THAT(std::string(e.what()),
               Catch::Matchers::Contains("h.yaml:1:8:") && Catch::Matchers::Contains("0x01"));
  }
  // yaml-cpp 0.7's LoadAll loops for ever on a ',' where a document's node would start (it
  // reads it as endless empty documents): at a line's start, or right after a top-level tag,
  // anchor, quoted scalar or flow collection (fuzz_scenario, minutes and an hour of it:
  // tests/fuzz/regressions/scenario/yaml_cpp_hang_*.yaml). The documents are counted with
  // yaml-cpp's parser, stopped at the second, so each ends with an error at its place: the ','
  // itself where the parser took it for a document, yaml-cpp's own message elsewhere.
  for (const auto& [text, place] : std::vector<std::pair<std::string, std::string>>{
           {"#cp).\n, Teg:  []\n", "c.yaml:2:1: error: YAML syntax: a ',' outside"},
           {", b\n", "c.yaml:1:1: error: YAML syntax: a ',' outside"},
           {"1 er' #0.led ft:\n  , forhe\n", "c.yaml:2:3: error: YAML syntax: a ',' outside"},
           {"!a, b\n", "c.yaml:1:3: error: YAML syntax: a ',' outside"},
           {"!a , b\n", "c.yaml:1:4: error: YAML syntax: a ',' outside"},
           {"&a !b, c\n", "c.yaml:1:6: error: YAML syntax: a ',' outside"},
           {"[a] , b\n", "c.yaml:1:5: error: YAML syntax: a ',' outside"},
           {"\"a\", b\n", "c.yaml:1:4: error: YAML syntax: a ',' outside"},
           {"'a', b\n", "c.yaml:1:4: error: YAML syntax: a ',' outside"},
           {"{a: 1}, b\n", "c.yaml:1:7: error: YAML syntax: a ',' outside"},
           {"name: x\nlist:\n  - a\n  , b\n", "c.yaml:4:3: error: YAML syntax:"},
           {"name: x\n!t, b\n", "c.yaml:2:3: error: YAML syntax:"},
           {"name: x\n---\nname: y\n",
            "c.yaml:2:1: error: a scenario file holds one YAML "
            "document, this is a second one"}}) {
    INFO(text);
    CHECK_THROWS_WITH(gpsatt::load_scenario_text(text, "c.yaml"), Catch::Matchers::Contains(place));
  }
  // Valid YAML with commas stays valid (each then fails for the missing name, not for YAML): a
  // plain scalar with brackets, a plain scalar's continuation line starting with a quote, a
  // verbatim tag, a ',' inside a plain scalar after a tag.
  for (const std::string& text :
       {std::string("x: d/run[1], b.csv\n"), std::string("x: a\n  'q', x\n"),
        std::string("duration_s: !<tag:yaml.org,2002:int> 10\n"), std::string("x: !!str a, b\n")}) {
    INFO(text);
    CHECK_THROWS_WITH(gpsatt::load_scenario_text(text, "v.yaml"),
                      Catch::Matchers::Contains("v.yaml:1:1: error: name: missing required key"));
  }
  // and the ',' where it belongs is untouched: in lists, quotes, comments and block scalars.
  CHECK_NOTHROW(
      gpsatt::load_scenario_text("name: 'x'\nseed: 1 # the paper's, at 1 s\nduration_s: "
                                 "10\ndisturbances: [\n  {type: constant, torque_nm: 0}\n  , "
                                 "{type: constant, torque_nm: 0}]\nmetrics: {skip_initial_s: 0}\n",
                                 "ok.yaml"));
  try {
    (void)gpsatt::load_scenario_text("name: x\nduration_s: 1\n", "g.yaml",
                                     {std::string("seed=1\x02", 7)});
    FAIL("a control character in --set was accepted");
  } catch (const gpsatt::InputError& e) {
    CHECK_THAT(std::string(e.what()),
               Catch::Matchers::Contains("--set") && Catch::Matchers::Contains("0x02"));
  }
}

TEST_CASE("a steady-state filter without a Riccati solution is bad input, found at load") {
  // 1e-170 deg of process noise squares to zero in double: the gain would be 0, the closed
  // loop on the unit circle. The error names the key's place, the filter and its parameters.
  const std::string m = error_of(
      "name: x\nduration_s: 10\nraw_attitude: {source: statistical}\nestimators:\n"
      "  - {name: kf, type: simple_kinematic, steady_state: true,\n"
      "     process_noise_std_deg: 1e-170}\n");
  CHECK_THAT(m, Contains("s.yaml:5:") && Contains("steady_state") &&
                    Contains("estimator 'kf' (simple_kinematic, steady_state)") &&
                    Contains("process noise 1e-170 deg") && Contains("did not converge") &&
                    Contains("closed-loop spectral radius 1 "));
  // The same filter time-varying loads: its covariance recursion needs no solution.
  CHECK(error_of("name: x\nduration_s: 10\nraw_attitude: {source: statistical}\nestimators:\n"
                 "  - {name: kf, type: simple_kinematic, process_noise_std_deg: 1e-170}\n") ==
        "no error");
}

TEST_CASE("an estimator's defaults are AttitudeFilterDefaults', bit for bit, for every type") {
  // One description of the defaults (AttitudeFilterDefaults): a scenario that gives no value
  // gets exactly the struct's own defaults, but for the measurement noise, whose default
  // depends on the type (the struct's is the simple filters' 0.20 deg).
  for (const char* type :
       {"simple_kinematic", "multipath_kinematic", "simple_dynamical", "multipath_dynamical"}) {
    const auto s = load_scenario_text(
                       std::string("name: x\nduration_s: 10\nraw_attitude: {source: statistical}\n"
                                   "estimators: [{name: k, type: ") +
                           type + "}]\n",
                       "s.yaml")
                       .scenario;
    REQUIRE(s.estimators.size() == 1);
    const gpsatt::AttitudeFilterConfig& c = s.estimators[0];
    const gpsatt::AttitudeFilterConfig own;
    INFO(type);
    CHECK(c.process_noise_std_rad == own.process_noise_std_rad);
    CHECK(c.process_noise_std_nm == own.process_noise_std_nm);
    CHECK(c.a_mp == own.a_mp);
    CHECK(c.b_mp_rad == own.b_mp_rad);
    CHECK(c.measurement_noise_std_rad ==
          gpsatt::AttitudeFilterDefaults::measurement_noise_std_deg(c.type) * gpsatt::kRadPerDeg);
    CHECK(c.inertia_kgm2 == own.inertia_kgm2);
    CHECK(c.steady_state == own.steady_state);
    CHECK(c.gate_sigma == own.gate_sigma);
  }
}
