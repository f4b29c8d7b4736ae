// Aliases and --set as a user meets them at the command line: each refusal exits 2 with one
// message naming its place (the file's line or the --set), and writes nothing.
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "cli_sandbox.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using gpsatt::test::Result;
using gpsatt::test::Sandbox;

namespace {

const std::string kHead = "name: cli\nseed: 5\nduration_s: 10\n";

// The 13-line scenario whose sweep values are nine levels of nested aliases (10⁹ values once
// expanded; validate, mc and sweep each walked them all).
std::string nested_sweep() {
  std::string text = kHead + "sweep:\n  - {keys: spacecraft.inertia_kgm2, values: &a0 [";
  for (int k = 0; k < 10; ++k) text += (k ? ", " : "") + std::to_string(200 + k);
  text += "]}\n";
  for (int level = 1; level < 9; ++level) {
    text += "  - {keys: seed, values: &a" + std::to_string(level) + " [";
    for (int k = 0; k < 10; ++k) text += (k ? ", *a" : "*a") + std::to_string(level - 1);
    text += "]}\n";
  }
  return text;
}

void check_refused(const Sandbox& box, const std::string& command, const std::string& message) {
  INFO(command);
  const fs::path out = box.path("out");
  const Result r = box.gpsatt(command + " --out " + out.string());
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains(message));
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK_FALSE(fs::exists(out));
}

}  // namespace

TEST_CASE("nested aliases are refused at once by validate, run, mc and sweep, naming the line") {
  Sandbox box;
  const std::string text = nested_sweep();
  REQUIRE(std::count(text.begin(), text.end(), '\n') == 13);
  const std::string file = box.write("nested.yaml", text).string();
  const std::string message =
      "nested.yaml:6:31: error: *a0 is an alias of a list: a scenario takes aliases (*name) of "
      "single values only; write the list out where it is used (its anchor is at line 5:45)";
  const Result v = box.gpsatt("validate " + file);
  CHECK(v.exit_code == 2);
  CHECK_THAT(v.err, Contains(message));
  check_refused(box, "run " + file, message);
  check_refused(box, "mc " + file + " --runs 2", message);
  check_refused(box, "sweep " + file + " --runs 2", message);
  // The same nesting given by a --set.
  check_refused(box,
                "run " + box.write("good.yaml", kHead).string() +
                    " --set 'disturbances=[&d {type: constant, torque_nm: 0}, *d, *d]'",
                "--set 'disturbances=[&d {type: constant, torque_nm: 0}, *d, *d]': error: *d is "
                "an alias of a map");
}

TEST_CASE("an error in the second --set names the second --set") {
  Sandbox box;
  const std::string file = box.write("good.yaml", kHead).string();
  check_refused(box, "run " + file + " --set duration_s=60 --set nothing.deeper.still=5",
                "--set 'nothing.deeper.still=5': error: unknown key 'nothing'");
  check_refused(box, "run " + file + " --set nothing.deeper.still=5",
                "--set 'nothing.deeper.still=5': error: unknown key 'nothing'");
  check_refused(box, "run " + file + " --set seed=2 --set estimators.0.name=a",
                "--set 'estimators.0.name=a': error: 'estimators' is not given, so it has no "
                "entry [0]");
  check_refused(box, "mc " + file + " --runs 2 --set seed=2 --set controller.reference.type=step",
                "--set 'controller.reference.type=step': error: controller.reference.final_deg: "
                "missing required key");
}

TEST_CASE("a value through an alias names the key's line and the anchor's") {
  Sandbox box;
  const std::string file =
      box.write("alias.yaml", kHead + "sample_time_s: &t 0.5\nlut: {fir: {order: *t}}\n").string();
  check_refused(box, "run " + file,
                "alias.yaml:5:13: error: lut.fir.order: expected a whole number, got '0.5' "
                "(through an alias of the value at line 4:16)");
}

TEST_CASE("a malformed index in a --set's path: exit 2 naming the --set, nothing written") {
  Sandbox box;
  const std::string file = box.write("good.yaml", kHead).string();
  for (const std::string index : {"0abc", "0x0", "+0", "0e0", "-1", "01", " 1"}) {
    const std::string argument = "disturbances." + index + ".amplitude_nm=0.02";
    check_refused(box, "run " + file + " --set seed=3 --set '" + argument + "'",
                  "--set '" + argument +
                      "': error: 'disturbances' is a list: expected an index, got '" + index + "'");
  }
  // "1.0" is entry 1 (there is one entry) and then a key "0".
  check_refused(box, "run " + file + " --set disturbances.1.0.amplitude_nm=0.02",
                "--set 'disturbances.1.0.amplitude_nm=0.02': error: 'disturbances' has 1 "
                "entries, no [1]");
  const Result v = box.gpsatt("validate " + file + " --set disturbances.0x0.amplitude_nm=0.02");
  CHECK(v.exit_code == 2);
  CHECK_THAT(v.err, StartsWith("--set 'disturbances.0x0.amplitude_nm=0.02': error:"));
}
