// The scenario's key table: consistent in itself, and the only source of the loader's defaults
// and ranges (a question it contradicts is a programming error, which every scenario loaded by
// the tests would raise).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>

#include "sim/scenario/keys.hpp"

namespace {

gpsatt::MapReader reader_of(const YAML::Node& document, const gpsatt::SourceMap& sources) {
  return gpsatt::MapReader(document, "", sources, YAML::Node(YAML::NodeType::Map),
                           &gpsatt::scenario_keys());
}

}  // namespace

TEST_CASE(
    "the key table: each default within its range and among its choices, each key documented") {
  using gpsatt::KeyDefault;
  using gpsatt::KeyType;
  std::size_t count = 0;
  for (const gpsatt::KeyGroup& g : gpsatt::scenario_keys().groups()) {
    for (const gpsatt::KeySpec& k : g.keys) {
      INFO(k.path);
      ++count;
      CHECK_FALSE(k.doc.empty());
      CHECK_FALSE(k.name().empty());
      if (k.type == KeyType::choice) CHECK_FALSE(k.choices.empty());
      const bool said = k.fallback == KeyDefault::computed || k.fallback == KeyDefault::none;
      if (said && k.type != KeyType::section)
        CHECK_FALSE(k.text.empty());  // the table says what the default is
      if (k.computed_bounds) CHECK_FALSE(k.allowed.empty());
      if (k.fallback != KeyDefault::fixed) continue;
      if (k.type == KeyType::number || k.type == KeyType::integer) {
        CHECK(k.bounds.contains(k.number));
      }
      if (k.type == KeyType::integer) CHECK(k.number == std::round(k.number));
      if (k.type == KeyType::choice) {
        CHECK(std::find(k.choices.begin(), k.choices.end(), k.text) != k.choices.end());
      }
    }
  }
  CHECK(count > 150);
}

TEST_CASE("a question the key table contradicts is a programming error") {
  const YAML::Node document = YAML::Load("controller: {kp_nm_per_rad: 3}");
  const gpsatt::SourceMap sources("<test>");
  gpsatt::MapReader top = reader_of(document, sources);
  CHECK_THROWS_AS(top.number("no_such_key"), std::logic_error);
  gpsatt::MapReader c = top.map("controller");
  CHECK(c.number("kp_nm_per_rad") == 3.0);
  CHECK(c.number("kd_nms_per_rad") == 226.0);  // the table's default
  // A default or a range in code where the table has its own; the wrong type; required.
  CHECK_THROWS_AS(c.number("max_torque_nm", 1.0), std::logic_error);
  CHECK_THROWS_AS(c.number("max_torque_nm", std::nullopt, gpsatt::Bounds::any()), std::logic_error);
  CHECK_THROWS_AS(c.integer("max_torque_nm"), std::logic_error);
  CHECK_THROWS_AS(c.required_number("max_torque_nm"), std::logic_error);
  // A computed default must be given.
  gpsatt::MapReader l = top.map("lut");
  CHECK_THROWS_AS(l.integer("apply_day"), std::logic_error);
  CHECK(l.integer("apply_day", 7) == 7);
  // An entry's key of one type is found under it, a shared key under the list.
  const YAML::Node items = YAML::Load("multipath: [{type: point}]");
  gpsatt::MapReader top2 = reader_of(items, sources);
  auto list = top2.list("multipath");
  REQUIRE(list.size() == 1);
  CHECK(list[0].required_choice("type") == "point");
  list[0].variant("point");
  CHECK(list[0].number("coefficient") == 0.05);
  CHECK(list[0].choice("frame") == "site");
  CHECK_THROWS_AS(list[0].number("half_u_m"), std::logic_error);  // a plane's key only
}

TEST_CASE("tuned.yaml's process-noise keys are the table's, with its unit conversion") {
  const gpsatt::KeySpec& kinematic =
      gpsatt::process_noise_key(gpsatt::FilterType::simple_kinematic);
  const gpsatt::KeySpec& dynamical =
      gpsatt::process_noise_key(gpsatt::FilterType::multipath_dynamical);
  CHECK(kinematic.name() == "process_noise_std_deg");
  CHECK(kinematic.scale == gpsatt::kRadPerDeg);
  CHECK(dynamical.name() == "process_noise_std_nm");
  CHECK(dynamical.scale == 1.0);
}

TEST_CASE("the reference lists every key of the table") {
  const std::string reference = gpsatt::scenario_reference_markdown();
  for (const gpsatt::KeyGroup& g : gpsatt::scenario_keys().groups()) {
    CHECK(reference.find("## " + g.title + "\n") != std::string::npos);
    for (const gpsatt::KeySpec& k : g.keys) {
      INFO(k.path);
      CHECK(reference.find("| `" + k.path + "` |") != std::string::npos);
    }
  }
}
