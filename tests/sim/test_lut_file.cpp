// The look-up table file: what lut build writes reads back cell for cell, bit for bit.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "../temp_dir.hpp"
#include "sim/io/lut_file.hpp"
#include "sim/io/yaml_reader.hpp"

TEST_CASE("a table file reads back the table it was written from") {
  gpsatt::MultipathTable t(2.0);
  t.set(3, 50, 0.0123456789012345, 40);
  t.set(4, 50, -0.1, 12);
  t.set(179, 89, 1e-17, 10);
  t.set(10, 60, std::nan(""), 3);  // too few samples: empty, says so
  t.provenance = {"a test"};
  const gpsatt::test::TempDir dir;
  const auto path = dir / "table.csv";
  std::ofstream(path) << gpsatt::format_table(t, 10);
  const gpsatt::MultipathTable r = gpsatt::read_table(path.string());
  CHECK(r.cell_deg() == 2.0);
  CHECK(r.filled_cells() == 3);
  CHECK(r.value(3, 50) == t.value(3, 50));
  CHECK(r.value(4, 50) == -0.1);
  CHECK(r.value(179, 89) == 1e-17);
  CHECK(r.samples(3, 50) == 40);
  CHECK_FALSE(r.has(10, 60));
  CHECK(r.samples(10, 60) == 3);
  REQUIRE(r.provenance.size() == 1);
  CHECK(r.provenance[0] == "a test");
  CHECK(std::abs(r.mean_adjacent_difference_cycles() - t.mean_adjacent_difference_cycles()) == 0.0);
}

TEST_CASE("a table file's header cannot be overridden or moved") {
  const gpsatt::test::TempDir dir;
  const auto path = dir / "bad.csv";
  const std::string head = "# format: 1\n# cell_deg: 4\n";
  const std::string columns = "azimuth_lo_deg,elevation_lo_deg,samples,value_cycles\n";
  const auto message = [&](const std::string& text) {
    std::ofstream(path) << text;
    try {
      gpsatt::read_table(path.string());
    } catch (const gpsatt::InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  using Catch::Matchers::Contains;
  CHECK_THAT(message(head + columns + "0,2,5,0.01\n# cell_deg: 2\n"),
             Contains(":5:") && Contains("after the column line"));
  CHECK_THAT(message(head + "# cell_deg: 2\n" + columns), Contains(":3:") && Contains("second"));
  CHECK_THAT(message("# cell_deg: 4\n" + columns), Contains("format"));
  CHECK_THAT(message(head + columns + "0,2,5,0.6\n"), Contains(":4:") && Contains("[-0.5, 0.5]"));
  CHECK_THAT(message(head + columns + "0,2,0,0.1\n"), Contains(":4:") && Contains("samples"));
  CHECK_THAT(message("# format: 1\n# cell_deg: 7\n" + columns), Contains("divides 180"));
}
