// The look-up table file: a header of '# key: value' lines (format, unit, frame, grid,
// provenance), then CSV rows, one per cell that received samples:
//   azimuth_lo_deg,elevation_lo_deg,samples,value_cycles
// value_cycles is "empty" for a cell with fewer samples than min_samples; cells absent from
// the file received none. Written by `gpsatt lut build`, read by scenarios
// (receiver.software.lut.file) and by `gpsatt lut apply`.
#pragma once

#include <string>

#include "estimators/multipath_table.hpp"

namespace gpsatt {

std::string format_table(const MultipathTable& table, int min_samples);

// Throws InputError naming the file and line of what is wrong.
MultipathTable read_table(const std::string& path);
// The same from the file's text (tests, fuzzing); `origin` names it in messages.
MultipathTable parse_table(const std::string& text, const std::string& origin);

// The whole text as a finite number (std::from_chars: no leading space, no trailing junk).
bool parse_finite_double(const std::string& text, double& value);

}  // namespace gpsatt
