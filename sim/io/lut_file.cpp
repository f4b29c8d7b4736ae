#include "sim/io/lut_file.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "sim/io/input_file.hpp"
#include "sim/io/yaml_reader.hpp"

namespace gpsatt {

std::string format_table(const MultipathTable& table, int min_samples) {
  std::string out;
  out += "# gpsatt multipath look-up table\n";
  out += "# format: 1\n";
  out +=
      "# unit: cycles of the L1 differential carrier phase (antenna 1 minus antenna 2); the "
      "value is the expected multipath error, subtracted from the measured phase\n";
  out += "# frame: antenna (azimuth from +y towards +x, elevation above the x-y plane), deg\n";
  out += "# cell_deg: " + format_double(table.cell_deg()) + "\n";
  out += "# min_samples: " + std::to_string(min_samples) + "\n";
  out += "# filled_cells: " + std::to_string(table.filled_cells()) + "\n";
  long pairs = 0;
  const double adjacent = table.mean_adjacent_difference_cycles(&pairs);
  out += "# mean_adjacent_difference_deg: " +
         (std::isnan(adjacent) ? std::string("none") : format_double(adjacent * 360.0)) + "\n";
  for (const std::string& line : table.provenance) out += "# provenance: " + line + "\n";
  out += "azimuth_lo_deg,elevation_lo_deg,samples,value_cycles\n";
  for (int j = 0; j < table.elevation_cells(); ++j) {
    for (int i = 0; i < table.azimuth_cells(); ++i) {
      if (table.samples(i, j) == 0) continue;
      out += format_double(i * table.cell_deg()) + "," +
             format_double(j * table.cell_deg() - 90.0) + "," +
             std::to_string(table.samples(i, j)) + "," +
             (table.has(i, j) ? format_double(table.value(i, j)) : std::string("empty")) + "\n";
    }
  }
  return out;
}

namespace {

[[noreturn]] void fail(const std::string& path, int line, const std::string& message) {
  throw InputError(path + ":" + std::to_string(line) + ": " + message);
}

}  // namespace

bool parse_finite_double(const std::string& text, double& value) {
  const char* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, value);
  return r.ec == std::errc() && r.ptr == end && std::isfinite(value);
}

MultipathTable parse_table(const std::string& text, const std::string& path) {
  std::istringstream in(text);
  std::string line;
  int number = 0;
  double cell_deg = 0.0;
  bool have_cell = false, have_columns = false, have_format = false;
  long filled_cells = -1;  // as the header says, where it does
  std::vector<std::string> provenance;
  std::vector<std::string> rows;
  std::vector<int> row_lines;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (line[0] == '#') {
      if (have_columns) fail(path, number, "a header line after the column line");
      const auto colon = line.find(':');
      if (colon == std::string::npos) continue;
      std::string key = line.substr(1, colon - 1);
      std::string value = line.substr(colon + 1);
      key.erase(0, key.find_first_not_of(' '));
      value.erase(0, value.find_first_not_of(' '));
      if ((key == "format" && have_format) || (key == "cell_deg" && have_cell)) {
        fail(path, number, "a second '# " + key + ":' line");
      }
      if (key == "format") {
        if (value != "1")
          fail(path, number, "format '" + value + "' is not one this version reads (1)");
        have_format = true;
      }
      if (key == "cell_deg") {
        if (!parse_finite_double(value, cell_deg) || !MultipathTable::valid_cell_deg(cell_deg)) {
          fail(path, number,
               "cell_deg must be a number in [0.1, 90] that divides 180, got '" + value + "'");
        }
        have_cell = true;
      }
      if (key == "filled_cells") {
        double n = 0.0;
        if (!parse_finite_double(value, n) || n < 0.0 || n > 1e9 || n != std::floor(n))
          fail(path, number, "filled_cells must be a whole number, got '" + value + "'");
        filled_cells = static_cast<long>(n);
      }
      if (key == "provenance") provenance.push_back(value);
      continue;
    }
    if (!have_columns) {
      if (line != "azimuth_lo_deg,elevation_lo_deg,samples,value_cycles") {
        fail(path, number,
             "expected the column line 'azimuth_lo_deg,elevation_lo_deg,samples,value_cycles'");
      }
      have_columns = true;
      continue;
    }
    if (line.back() == ',') fail(path, number, "a trailing comma: expected 4 fields");
    rows.push_back(line);
    row_lines.push_back(number);
  }
  if (!have_format) fail(path, number, "no '# format:' line: not a look-up table file");
  if (!have_cell) fail(path, number, "no '# cell_deg:' line in the header");
  if (!have_columns) fail(path, number, "no column line: not a look-up table file");
  // Every line of a table ends with a newline: a file without one at its end was cut short.
  if (!text.empty() && text.back() != '\n')
    fail(path, number, "the file ends within a line: a table cut short?");
  MultipathTable table(cell_deg);
  table.provenance = provenance;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    std::vector<std::string> fields;
    std::stringstream ss(rows[r]);
    std::string f;
    while (std::getline(ss, f, ',')) fields.push_back(f);
    const int at = row_lines[r];
    if (fields.size() != 4)
      fail(path, at, "expected 4 fields, got " + std::to_string(fields.size()));
    double az, el, samples;
    if (!parse_finite_double(fields[0], az) || az < 0.0 || az >= 360.0) {
      fail(path, at, "azimuth_lo_deg must be a number in [0, 360), got '" + fields[0] + "'");
    }
    if (!parse_finite_double(fields[1], el) || el < -90.0 || el >= 90.0) {
      fail(path, at, "elevation_lo_deg must be a number in [-90, 90), got '" + fields[1] + "'");
    }
    if (!parse_finite_double(fields[2], samples) || samples < 1.0 || samples > 2147483647.0 ||
        samples != std::floor(samples)) {
      fail(path, at,
           "samples must be a whole number from 1 to 2147483647, got '" + fields[2] + "'");
    }
    const double ia = az / cell_deg, ie = (el + 90.0) / cell_deg;
    if (std::abs(ia - std::round(ia)) > 1e-6 || std::abs(ie - std::round(ie)) > 1e-6) {
      fail(path, at, "the cell's corner is not on the " + format_double(cell_deg) + " deg grid");
    }
    double value = std::nan("");
    if (fields[3] != "empty" && (!parse_finite_double(fields[3], value) || std::abs(value) > 0.5)) {
      // A multipath error beyond half a cycle is not one a phase can show.
      fail(path, at,
           "value_cycles must be a number in [-0.5, 0.5] or 'empty', got '" + fields[3] + "'");
    }
    const int i = static_cast<int>(std::lround(ia)), j = static_cast<int>(std::lround(ie));
    if (i >= table.azimuth_cells() || j >= table.elevation_cells()) {
      fail(path, at, "the cell lies outside the grid");
    }
    if (table.samples(i, j) != 0) fail(path, at, "a second row for this cell");
    table.set(i, j, value, static_cast<int>(samples));
  }
  if (filled_cells >= 0 && table.filled_cells() != filled_cells) {
    fail(path, number,
         "the header says " + std::to_string(filled_cells) + " filled cells, the rows hold " +
             std::to_string(table.filled_cells()) + ": a table cut short?");
  }
  return table;
}

MultipathTable read_table(const std::string& path) {
  check_input_file(path, kMaxTableBytes, "look-up table file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the look-up table file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_table(text.str(), path);
}

}  // namespace gpsatt
