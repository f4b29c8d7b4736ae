// The run's CSV writer: its rows, formatted on a thread of their own, reach the file whole and
// in order, each number the shortest text that reads back as the same double.
#include <catch2/catch.hpp>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "../temp_dir.hpp"
#include "sim/engine/run_csv.hpp"
#include "sim/scenario/scenario_loader.hpp"

namespace {

gpsatt::Scenario plain_scenario() {
  return gpsatt::load_scenario_text("name: csv\nseed: 1\nduration_s: 10\n", "<test>").scenario;
}

// An epoch whose values are known: t = k s, θ = k · 1e-3 + 1/3 rad (17 significant digits
// in degrees), torques of every magnitude from 1e-300 to 1e300.
gpsatt::EpochRecord epoch(int k) {
  gpsatt::EpochRecord e;
  e.t_ns = static_cast<gpsatt::TimeNs>(k) * 1'000'000'000;
  e.truth.theta_rad = k * 1e-3 + 1.0 / 3.0;
  e.control_torque_nm = std::pow(10.0, (k % 601) - 300) * (k % 2 == 0 ? 1.0 : -1.0 / 7.0);
  return e;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) cells.push_back(cell);
  return cells;
}

// The whole text as a double (NaN if it is not one).
double read_double(const std::string& text) {
  double v = 0.0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  return r.ec == std::errc() && r.ptr == text.data() + text.size() ? v : std::nan("");
}

}  // namespace

TEST_CASE("run CSV: 50,000 rows (about 80 chunks of the writing thread) whole, in order, exact") {
  const gpsatt::Scenario s = plain_scenario();
  const gpsatt::test::TempDir dir;
  std::optional<gpsatt::OutputFile> timeseries, observations;
  timeseries.emplace(dir.path(), "timeseries.csv");
  constexpr int kRows = 50000;
  {
    gpsatt::RunCsvWriter writer(s, timeseries, observations);
    for (int k = 0; k < kRows; ++k) writer.on_epoch(epoch(k));
    writer.finish();
  }
  timeseries->commit();
  std::ifstream in(dir / "timeseries.csv");
  std::string line;
  REQUIRE(std::getline(in, line));
  const auto header = split(line);
  REQUIRE(header.size() >= 8);
  CHECK(header[0] == "t_s");
  CHECK(header[1] == "truth_theta_deg");
  CHECK(header[6] == "control_torque_nm");
  int k = 0;
  int mismatches = 0;
  while (std::getline(in, line)) {
    const auto cells = split(line);
    const gpsatt::EpochRecord e = epoch(k);
    // Every row has the header's columns; t_s counts up; the numbers read back bit for bit
    // (from_chars of to_chars' shortest text is exact: the C++ standard's round-trip guarantee).
    const bool ok = cells.size() == header.size() && cells[0] == std::to_string(k) &&
                    read_double(cells[1]) == e.truth.theta_rad * (180.0 / std::numbers::pi) &&
                    read_double(cells[6]) == e.control_torque_nm;
    mismatches += ok ? 0 : 1;
    ++k;
  }
  CHECK(k == kRows);
  CHECK(mismatches == 0);
}

TEST_CASE("run CSV: a writer dropped before finish (the run failed) stops its thread, no file") {
  const gpsatt::Scenario s = plain_scenario();
  const gpsatt::test::TempDir dir;
  {
    std::optional<gpsatt::OutputFile> timeseries, observations;
    timeseries.emplace(dir.path(), "timeseries.csv");
    gpsatt::RunCsvWriter writer(s, timeseries, observations);
    for (int k = 0; k < 30000; ++k) writer.on_epoch(epoch(k));
    // Destroyed here unfinished: the writer first (joining its thread), then the file, which
    // removes its temporary.
  }
  CHECK_FALSE(std::filesystem::exists(dir / "timeseries.csv"));
  CHECK(std::filesystem::is_empty(dir.path()));
}
