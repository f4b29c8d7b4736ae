// Reading the GPS sections of a scenario: gps, multipath, receiver.
#pragma once

#include "sim/io/yaml_reader.hpp"
#include "sim/scenario/scenario.hpp"

namespace gpsatt {

// Reads `gps`, `multipath` and `receiver` from the top-level map (all three only with `gps`).
void read_gps_sections(MapReader& top, GpsConfig& gps);

// The reflector sets behind the presets.
MultipathParams estec_facility_reflectors();
MultipathParams leo_spacecraft_reflectors();

}  // namespace gpsatt
